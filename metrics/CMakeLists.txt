# metrics/: records, aggregation, statistics, reports.
add_library(rappids_metrics INTERFACE)
target_include_directories(rappids_metrics INTERFACE ${PROJECT_SOURCE_DIR})
