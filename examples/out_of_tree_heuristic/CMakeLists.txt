# An out-of-tree heuristic: a project of its own that uses the installed
# rappids-bench libraries through find_package(rappids). It adds a sampler,
# "goal-window", registers it next to the built-in strategies and runs a
# suite with one more variant that uses it.
#
#   cmake --install <rappids build> --prefix /tmp/rappids         # the package
#   cmake -S examples/out_of_tree_heuristic -B /tmp/ex -DCMAKE_PREFIX_PATH=/tmp/rappids
#   cmake --build /tmp/ex
#   /tmp/ex/goal_window_suite /tmp/rappids/share/rappids/suites/smoke.yaml /tmp/ex/out
#
# CTest's out_of_tree_example (scripts/test_out_of_tree.py) does exactly this.
cmake_minimum_required(VERSION 3.22)
project(rappids_goal_window LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rappids 0.1 REQUIRED)

add_executable(goal_window_suite main.cpp goal_window_sampler.cpp)
target_compile_options(goal_window_suite PRIVATE -Wall -Wextra)
target_link_libraries(goal_window_suite PRIVATE rappids::harness)
# Where the installed package keeps its suites (for a default suite path).
target_compile_definitions(goal_window_suite PRIVATE RAPPIDS_SUITES_DIR="${rappids_SUITES_DIR}")
