# scenes/: the world. Embree's headers are confined to this folder's embree_*.cpp
# files, Assimp's to mesh_import.cpp (test_embree_confinement).

# The validation helpers every library's config structs use (header-only).
add_library(rappids_check INTERFACE)
target_include_directories(rappids_check INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
rappids_export_library(rappids_check check)

# The camera data model the planner also uses (header-only, no Embree).
add_library(rappids_camera_model INTERFACE)
target_include_directories(rappids_camera_model INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_camera_model INTERFACE rappids_check Eigen3::Eigen)
rappids_export_library(rappids_camera_model camera_model)

file(GLOB scenes_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rappids_scenes ${scenes_sources})
target_include_directories(rappids_scenes PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_scenes PUBLIC rappids_camera_model Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
                      PRIVATE embree assimp::assimp PNG::PNG ZLIB::ZLIB)
rappids_export_library(rappids_scenes scenes)

rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/test LIBS rappids_scenes LIBRARY)
