cmake_minimum_required(VERSION 3.22)
project(rappids_bench VERSION 0.1.0 LANGUAGES CXX)

# Release by default: this is a benchmark harness.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Portable code generation by default, so that results computed on one x86-64
# machine are bit-identical on another: no -march=native, no FMA contraction.
option(RAPPIDS_NATIVE "Compile with -march=native (results may differ across CPUs)" OFF)
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
if(RAPPIDS_NATIVE)
  add_compile_options(-march=native)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# Dependencies: Debian 12 packages, installed by scripts/install-deps.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(embree 3.13 REQUIRED)
find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

enable_testing()
include(GoogleTest)

# rappids_add_test(<name> SOURCES ... LIBS ...): one GoogleTest executable
# registered with CTest (one CTest entry per test case).
function(rappids_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  # Tests find the sources (suites, fixtures) and the built rappids-bench
  # through these compile-time paths (and RAPPIDS_BINARY_DIR in the environment).
  target_compile_definitions(${name} PRIVATE RAPPIDS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             RAPPIDS_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "RAPPIDS_BINARY_DIR=${PROJECT_BINARY_DIR}")
endfunction()

# rappids_add_tests_in(<dir> LIBS ...): every <dir>/test_*.cpp becomes its
# own test executable named after the file, so each builds on its own.
function(rappids_add_tests_in dir)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  file(GLOB tests CONFIGURE_DEPENDS ${dir}/test_*.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    rappids_add_test(${name} SOURCES ${src} LIBS ${T_LIBS})
  endforeach()
endfunction()

# Provenance baked into the binaries (commit at configure time is refreshed
# on every build by the generated header below).
add_custom_target(rappids_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/rappids_build_info.hpp
          -DCXX_ID=${CMAKE_CXX_COMPILER_ID} -DCXX_VERSION=${CMAKE_CXX_COMPILER_VERSION}
          "-DCXX_FLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} -ffp-contract=off"
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${PROJECT_SOURCE_DIR}/scripts/build_info.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/rappids_build_info.hpp)
add_library(rappids_build_info INTERFACE)
add_dependencies(rappids_build_info rappids_version_header)
target_include_directories(rappids_build_info INTERFACE ${PROJECT_BINARY_DIR}/generated)

add_subdirectory(scenes)
add_subdirectory(planners)
add_subdirectory(metrics)
add_subdirectory(bench)
