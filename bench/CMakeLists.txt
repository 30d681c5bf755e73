# bench/: the harness. bench/sim is the simulated vehicle, bench/checks the
# checker's Monte-Carlo studies, bench/cli the rappids-bench executable,
# bench/micro the Google Benchmark kernels.
add_subdirectory(sim)

# The harness: episodes, suites, batch running (everything the CLI drives).
file(GLOB harness_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/harness/*.cpp)
add_library(rappids_harness ${harness_sources})
target_include_directories(rappids_harness PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_harness PUBLIC rappids_scenes rappids_planners rappids_planner_testing rappids_metrics rappids_sim
                      nlohmann_json::nlohmann_json yaml-cpp OpenMP::OpenMP_CXX
                      PRIVATE $<BUILD_INTERFACE:rappids_build_info>)  # provenance.cpp
# The shipped platform profiles (platform_profile_json.cpp falls back to them).
target_compile_definitions(rappids_harness PRIVATE RAPPIDS_PLATFORMS_DIR="${PROJECT_SOURCE_DIR}/bench/platforms"
                           # command_line.cpp writes paths inside the source tree relative to it
                           RAPPIDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rappids_export_library(rappids_harness harness)

# The checker's Monte-Carlo studies (`rappids-bench check`): the paper's three
# tests on synthetic and forest images. Their own room, beside the episode
# machinery, not in it: they need scenes, the planner and its test support only.
file(GLOB checks_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/checks/*.cpp)
add_library(rappids_checks ${checks_sources})
target_include_directories(rappids_checks PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(rappids_checks PUBLIC rappids_scenes rappids_planners rappids_planner_testing
                      nlohmann_json::nlohmann_json)
rappids_export_library(rappids_checks checks)

# The rappids-bench executable: one cmd_<name>.cpp per subcommand.
if(RAPPIDS_BUILD_CLI)
  file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
  add_executable(rappids-bench ${cli_sources})
  target_include_directories(rappids-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(rappids-bench PRIVATE rappids_harness rappids_difficulty rappids_checks
                        rappids_build_info CLI11::CLI11 nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
endif()

# Google Benchmark kernels and the instruction-count driver.
if(RAPPIDS_BUILD_BENCHMARKS)
  add_subdirectory(micro)
endif()

if(NOT RAPPIDS_BUILD_TESTS)
  return()
endif()

# Tests of the CLI and the harness (they may run the rappids-bench binary,
# whose path they get from RAPPIDS_BINARY_DIR). The cases that run the binary
# or whole suites are labelled "integration" (gtest suites named Cli*,
# Replay*, SuiteRun* and cases ending in ThroughTheBinary); the rest "unit".
rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/test
                     LIBS rappids_harness rappids_difficulty
                     INTEGRATION "Cli*:Replay.*:ReplayFrames.*:*ThroughTheBinary:SuiteRun*:RunIntegrity.*")
rappids_add_tests_in(${CMAKE_CURRENT_SOURCE_DIR}/checks/test LIBS rappids_checks INTEGRATION "Cli*")

# The nightly regression comparator's own tests, paper_effects.py's (scipy), and
# those of the cause reports and the failure gallery's plots (matplotlib), the
# scene difficulty report's (scipy, matplotlib) and the scripts' one records
# reader's (rappids_records.py).
add_test(NAME nightly_compare COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_nightly_compare.py)
add_test(NAME paper_effects COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_paper_effects.py)
add_test(NAME gallery_scripts COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_gallery_scripts.py)
add_test(NAME difficulty_report COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_difficulty_report.py)
add_test(NAME rappids_records COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_rappids_records.py)
add_test(NAME plot_tradeoffs COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_plot_tradeoffs.py)
set_tests_properties(nightly_compare paper_effects gallery_scripts difficulty_report rappids_records plot_tradeoffs
                     PROPERTIES LABELS unit)

# CI's reproducibility check of the committed paper results: replay a spread
# sample of the paper suite's episodes (one per variant, spread over densities) and compare them with the recorded
# records (exit 1 on any difference). Only once results/paper is committed.
# (Configuring again when results/ changes picks the test up once they land.)
if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/results)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/results)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/results/paper/run.json)
  add_test(NAME paper_reproducible
           COMMAND rappids-bench replay ${PROJECT_SOURCE_DIR}/bench/suites/paper.yaml --sample 15
                   --compare ${PROJECT_SOURCE_DIR}/results/paper --out ${CMAKE_CURRENT_BINARY_DIR}/paper_replay)
  set_tests_properties(paper_reproducible PROPERTIES LABELS reproducibility)
endif()
# The same for the committed trade-off curves (scripts/reproduce-tradeoffs).
foreach(grid speed budget)
  if(EXISTS ${PROJECT_SOURCE_DIR}/results/tradeoffs/${grid}/run.json)
    add_test(NAME tradeoffs_${grid}_reproducible
             COMMAND rappids-bench replay ${PROJECT_SOURCE_DIR}/bench/suites/tradeoffs_${grid}.yaml --sample 15
                     --compare ${PROJECT_SOURCE_DIR}/results/tradeoffs/${grid}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/tradeoffs_${grid}_replay)
    set_tests_properties(tradeoffs_${grid}_reproducible PROPERTIES LABELS reproducibility)
  endif()
endforeach()
