# metrics/difficulty/: how hard a scene is (issue 15 part 4), from its
# SceneGeometry's ground truth and its Mission. Its own library because it
# needs scenes (rappids_metrics does not).
file(GLOB difficulty_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rappids_difficulty ${difficulty_sources})
target_include_directories(rappids_difficulty PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_difficulty PUBLIC rappids_scenes rappids_check Eigen3::Eigen nlohmann_json::nlohmann_json)
rappids_export_library(rappids_difficulty difficulty)

rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/test LIBS rappids_difficulty LIBRARY)
