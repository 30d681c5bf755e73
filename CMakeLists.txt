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

# What to build. The libraries (rappids::scenes, planners, metrics, sim,
# harness) always; the rest is optional, so that a library-only build for an
# out-of-tree heuristic needs neither GoogleTest, Google Benchmark nor CLI11:
#   cmake -S . -B build -DRAPPIDS_BUILD_TESTS=OFF -DRAPPIDS_BUILD_CLI=OFF -DRAPPIDS_BUILD_BENCHMARKS=OFF
option(RAPPIDS_BUILD_CLI "Build the rappids-bench executable (needs CLI11)" ON)
option(RAPPIDS_BUILD_TESTS "Build the tests and register them with CTest (needs GoogleTest and RAPPIDS_BUILD_CLI)" ON)
option(RAPPIDS_BUILD_BENCHMARKS "Build the Google Benchmark kernels, rappids_micro (needs Google Benchmark)" ON)
if(RAPPIDS_BUILD_TESTS AND NOT RAPPIDS_BUILD_CLI)
  message(FATAL_ERROR "RAPPIDS_BUILD_TESTS=ON needs RAPPIDS_BUILD_CLI=ON (the integration tests run rappids-bench)")
endif()

# Code generation and checking flags of the project's own targets. They are
# directory options (add_compile_options), so they never reach a consumer of
# the installed package (rappids-config.cmake).
# Portable code generation by default, so that results computed on one x86-64
# machine are bit-identical on another: no -march=native, no FMA contraction.
option(RAPPIDS_NATIVE "Compile with -march=native (results may differ across CPUs)" OFF)
option(RAPPIDS_WERROR "Treat compiler warnings in the project's own code as errors" ON)
set(RAPPIDS_SANITIZE "" CACHE STRING
    "Sanitizers for the project's code, -fsanitize=<this>, e.g. address,undefined (scripts/test-sanitize)")
option(RAPPIDS_GLIBCXX_ASSERTIONS "Checked libstdc++ (-D_GLIBCXX_ASSERTIONS: bounds of operator[], front() of empty...)" OFF)
set(rappids_codegen_options -ffp-contract=off)
if(RAPPIDS_NATIVE)
  list(APPEND rappids_codegen_options -march=native)
endif()
if(RAPPIDS_SANITIZE)
  # Every finding is fatal (a failed test), and stacks stay readable.
  list(APPEND rappids_codegen_options -fsanitize=${RAPPIDS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${RAPPIDS_SANITIZE})
endif()
if(RAPPIDS_GLIBCXX_ASSERTIONS)
  list(APPEND rappids_codegen_options -D_GLIBCXX_ASSERTIONS)
endif()
set(rappids_warning_options -Wall -Wextra -Wpedantic)
# GCC 12's -Wmaybe-uninitialized is wrong about libstdc++'s own <regex> under
# -fsanitize=address at -O1 (GCC bug 105616: a std::function inside _State
# "may be used uninitialized"), which -Werror makes fatal. Only the sanitizer
# build drops it; the Release build keeps the warning.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND RAPPIDS_SANITIZE MATCHES "address")
  list(APPEND rappids_warning_options -Wno-maybe-uninitialized)
endif()
if(RAPPIDS_WERROR)
  list(APPEND rappids_warning_options -Werror)
endif()
add_compile_options(${rappids_warning_options} ${rappids_codegen_options})
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# Dependencies: Debian 12 packages, installed by scripts/install-deps. The
# libraries' own (rappids-config.cmake finds them again for a consumer):
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(embree 3.13 REQUIRED)
find_package(assimp 5 REQUIRED)  # mesh scenes: scenes/mesh_import.cpp only
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# Only for the optional parts:
if(RAPPIDS_BUILD_CLI)
  find_package(CLI11 REQUIRED)
endif()
if(RAPPIDS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(RAPPIDS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()

# rappids_add_test(<name> SOURCES ... LIBS ... [INTEGRATION <gtest filter>] [LIBRARY]):
# one GoogleTest executable registered with CTest (one CTest entry per test
# case). Cases matching the INTEGRATION filter (gtest syntax, e.g.
# "Cli*:SuiteRun*") get the CTest label "integration", all others "unit";
# LIBRARY marks the tests of the libraries below the harness (scenes,
# planners, metrics, the simulator), whose unit cases are "library-unit":
#   ctest -L unit          the fast, self-contained cases (both labels)
#   ctest -L library       the unit cases of the libraries (CI's sanitizer run)
#   ctest -L integration   cases that run rappids-bench or whole suites
#   ctest -L reproducibility   replays of committed records (paper_reproducible)
function(rappids_add_test name)
  if(NOT RAPPIDS_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "LIBRARY" "INTEGRATION" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  # Tests find the sources (suites, fixtures) and the built rappids-bench
  # through these compile-time paths (and RAPPIDS_BINARY_DIR in the environment).
  target_compile_definitions(${name} PRIVATE RAPPIDS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             RAPPIDS_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(environment ENVIRONMENT "RAPPIDS_BINARY_DIR=${PROJECT_BINARY_DIR}")
  # One label per case (gtest_discover_tests flattens a list of labels):
  # a library's unit cases are "library-unit", which `ctest -L unit` (a
  # regular expression) still selects.
  set(unit_label unit)
  if(T_LIBRARY)
    set(unit_label library-unit)
    set_property(GLOBAL APPEND PROPERTY RAPPIDS_LIBRARY_TEST_EXECUTABLES ${name})
  endif()
  if(T_INTEGRATION)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${T_INTEGRATION}"
                         PROPERTIES ${environment} LABELS integration)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${T_INTEGRATION}"
                         PROPERTIES ${environment} LABELS ${unit_label})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${environment} LABELS ${unit_label})
  endif()
  set_property(GLOBAL APPEND PROPERTY RAPPIDS_TEST_EXECUTABLES ${name})
endfunction()

# rappids_add_tests_in(<dir> LIBS ... [INTEGRATION <gtest filter>]): every
# <dir>/test_*.cpp becomes its own test executable named after the file, so
# each builds on its own.
function(rappids_add_tests_in dir)
  cmake_parse_arguments(T "LIBRARY" "INTEGRATION" "LIBS" ${ARGN})
  set(library)
  if(T_LIBRARY)
    set(library LIBRARY)
  endif()
  file(GLOB tests CONFIGURE_DEPENDS ${dir}/test_*.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    rappids_add_test(${name} SOURCES ${src} LIBS ${T_LIBS} INTEGRATION "${T_INTEGRATION}" ${library})
  endforeach()
endfunction()

# rappids_export_library(<target> <name>): the library is rappids::<name>,
# inside this build (an ALIAS) and in the installed package (find_package(rappids)).
function(rappids_export_library target name)
  add_library(rappids::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY RAPPIDS_EXPORTED_LIBRARIES ${target})
endfunction()

# Provenance baked into the binaries (commit at configure time is refreshed
# on every build by the generated header below). The flags are those the
# libraries' sources compile with in this configuration, in command-line
# order: CMAKE_CXX_FLAGS, the build type's flags, PIC, the project's
# options above (warnings, -ffp-contract=off, -march=native, sanitizers,
# assertions), OpenMP, the language standard. scripts/test_build_flags.py
# (CTest build_flags) checks them against compile_commands.json.
string(TOUPPER "${CMAKE_BUILD_TYPE}" rappids_build_type_uc)
string(JOIN " " rappids_recorded_flags ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${rappids_build_type_uc}}
       ${CMAKE_CXX_COMPILE_OPTIONS_PIC} ${rappids_warning_options} ${rappids_codegen_options}
       ${OpenMP_CXX_FLAGS} ${CMAKE_CXX20_STANDARD_COMPILE_OPTION})
string(REGEX REPLACE "[ \t]+" " " rappids_recorded_flags "${rappids_recorded_flags}")
add_custom_target(rappids_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/rappids_build_info.hpp
          -DCXX_ID=${CMAKE_CXX_COMPILER_ID} -DCXX_VERSION=${CMAKE_CXX_COMPILER_VERSION}
          "-DCXX_FLAGS=${rappids_recorded_flags}"
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${PROJECT_SOURCE_DIR}/scripts/build_info.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/rappids_build_info.hpp)
# Only the harness's provenance.cpp and the benchmark main include it (not
# installed: a consumer records its own build).
add_library(rappids_build_info INTERFACE)
add_dependencies(rappids_build_info rappids_version_header)
target_include_directories(rappids_build_info INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)

add_subdirectory(scenes)
add_subdirectory(planners)
add_subdirectory(metrics)
add_subdirectory(bench)

if(RAPPIDS_BUILD_TESTS)
  # Every test executable (not rappids-bench, not the benchmarks): what
  # scripts/test-sanitize builds before `ctest -L unit`.
  get_property(rappids_test_executables GLOBAL PROPERTY RAPPIDS_TEST_EXECUTABLES)
  add_custom_target(rappids_test_executables)
  add_dependencies(rappids_test_executables ${rappids_test_executables})
  # Those of the libraries only (LIBRARY): what CI's sanitizer run builds
  # before `ctest -L library` (scripts/test-sanitize ci).
  get_property(rappids_library_test_executables GLOBAL PROPERTY RAPPIDS_LIBRARY_TEST_EXECUTABLES)
  add_custom_target(rappids_library_test_executables)
  add_dependencies(rappids_library_test_executables ${rappids_library_test_executables})
  # The recorded provenance flags are the ones the sources compile with.
  add_test(NAME build_flags COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_build_flags.py
                                    ${PROJECT_BINARY_DIR})
  set_tests_properties(build_flags PROPERTIES LABELS unit)
  # examples/out_of_tree_heuristic built against this build's installed
  # package, run in a suite, its records checked (scripts/test_out_of_tree.py).
  add_test(NAME out_of_tree_example COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_out_of_tree.py
                                            ${PROJECT_BINARY_DIR})
  set_tests_properties(out_of_tree_example PROPERTIES LABELS integration TIMEOUT 900)
endif()

# The installed package: headers under include/rappids (included as
# "planners/sampler.hpp" etc.), the static libraries, rappids-config.cmake
# with the rappids:: targets, and the shipped suites under share/rappids.
#   cmake --install build --prefix /opt/rappids
#   (a consumer) find_package(rappids) ... target_link_libraries(app PRIVATE rappids::harness)
# examples/out_of_tree_heuristic is such a consumer (CTest out_of_tree_example).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(RAPPIDS_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/rappids)
set(RAPPIDS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/rappids)
get_property(rappids_exported_libraries GLOBAL PROPERTY RAPPIDS_EXPORTED_LIBRARIES)
install(TARGETS ${rappids_exported_libraries} EXPORT rappids-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${RAPPIDS_INSTALL_INCLUDEDIR})
foreach(dir scenes planners metrics bench/sim bench/harness bench/checks)
  get_filename_component(parent ${dir} DIRECTORY)
  install(DIRECTORY ${dir} DESTINATION ${RAPPIDS_INSTALL_INCLUDEDIR}/${parent}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "test" EXCLUDE
          PATTERN "embree_internal.hpp" EXCLUDE)  # Embree types: the library's own
endforeach()
file(GLOB rappids_suites ${PROJECT_SOURCE_DIR}/bench/suites/*.yaml)
install(FILES ${rappids_suites} DESTINATION ${CMAKE_INSTALL_DATADIR}/rappids/suites)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/suites/meshes DESTINATION ${CMAKE_INSTALL_DATADIR}/rappids/suites)
# Platform profiles, found by suites as ../platforms/<name>.json.
file(GLOB rappids_platforms ${PROJECT_SOURCE_DIR}/bench/platforms/*.json)
install(FILES ${rappids_platforms} DESTINATION ${CMAKE_INSTALL_DATADIR}/rappids/platforms)
install(EXPORT rappids-targets NAMESPACE rappids:: DESTINATION ${RAPPIDS_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/rappids-config.cmake.in ${PROJECT_BINARY_DIR}/rappids-config.cmake
                              INSTALL_DESTINATION ${RAPPIDS_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rappids-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rappids-config.cmake ${PROJECT_BINARY_DIR}/rappids-config-version.cmake
        DESTINATION ${RAPPIDS_INSTALL_CMAKEDIR})
if(RAPPIDS_BUILD_CLI)
  install(TARGETS rappids-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
