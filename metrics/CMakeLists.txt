# metrics/: records, aggregation, statistics, reports.
file(GLOB metrics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rappids_metrics ${metrics_sources})
target_include_directories(rappids_metrics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_metrics PUBLIC rappids_check rappids_plan_stats Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
rappids_export_library(rappids_metrics metrics)

# Tests read the gzip output back with zlib.
rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/test LIBS rappids_metrics ZLIB::ZLIB LIBRARY)
add_subdirectory(difficulty)
