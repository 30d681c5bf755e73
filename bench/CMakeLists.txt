# bench/: the harness. bench/sim is the simulated vehicle, bench/cli the
# rappids-bench executable, bench/micro the Google Benchmark kernels.
add_executable(rappids-bench
  cli/main.cpp
  cli/cmd_scene.cpp
  cli/cmd_render.cpp
)
target_include_directories(rappids-bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rappids-bench PRIVATE rappids_scenes rappids_planners rappids_metrics
                      rappids_build_info CLI11::CLI11 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
