# Google Benchmark kernels (rappids_micro) and the instruction-count driver
# (rappids_counts). The nightly kernels themselves (nightly_kernels.cpp) are
# compiled per variant: the normal one, and test-only variants with planted
# extra work (RAPPIDS_PLANTED_EXTRA_WORK_PERCENT, see nightly_kernels.hpp)
# that the nightly checks must catch. Only the tests use the *_planted* targets.
file(GLOB micro_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bm_*.cpp)
# The benchmarks as objects, so that every BENCHMARK() registration is linked.
add_library(rappids_micro_benchmarks OBJECT ${micro_sources})
target_include_directories(rappids_micro_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rappids_micro_benchmarks PUBLIC rappids_harness rappids_checks benchmark::benchmark OpenMP::OpenMP_CXX
                      PRIVATE rappids_build_info)  # bm_main.cpp puts the build into the JSON context

# rappids_micro_variant(<suffix> <percent>): rappids_micro<suffix> and
# rappids_counts<suffix> with <percent> planted extra work (0: none).
function(rappids_micro_variant suffix percent)
  add_library(rappids_nightly_kernels${suffix} STATIC ${CMAKE_CURRENT_SOURCE_DIR}/nightly_kernels.cpp)
  target_include_directories(rappids_nightly_kernels${suffix} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(rappids_nightly_kernels${suffix} PUBLIC rappids_harness)
  if(percent GREATER 0)
    target_compile_definitions(rappids_nightly_kernels${suffix} PRIVATE RAPPIDS_PLANTED_EXTRA_WORK_PERCENT=${percent})
  endif()
  add_executable(rappids_micro${suffix} $<TARGET_OBJECTS:rappids_micro_benchmarks>)
  target_link_libraries(rappids_micro${suffix} PRIVATE rappids_micro_benchmarks rappids_nightly_kernels${suffix}
                        benchmark::benchmark OpenMP::OpenMP_CXX)
  add_executable(rappids_counts${suffix} ${CMAKE_CURRENT_SOURCE_DIR}/count_main.cpp)
  target_link_libraries(rappids_counts${suffix} PRIVATE rappids_nightly_kernels${suffix} benchmark::benchmark)
  # Next to rappids-bench, where scripts/nightly and the tests look.
  set_target_properties(rappids_micro${suffix} rappids_counts${suffix} PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()
rappids_micro_variant("" 0)
rappids_micro_variant("_planted20" 20)
rappids_micro_variant("_planted3" 3)

# The nightly checks on these builds: A/B (a busy core, a planted slowdown)
# and instruction counts of the planted variants (scripts/test_nightly_ab.py);
# and CI's instruction-count check of every nightly kernel against the
# committed counts (results/baselines/counts.json; about 30 s of CPU under
# Valgrind). A change that moves a kernel's instruction count by more than
# 1 % refreshes the counts in the same commit (scripts/kernel_counts.py run
# --out results/baselines/counts.json), as a change of records does.
# nightly_ab runs alone (RUN_SERIAL): its same-build case checks that a
# steady busy process cancels out of the interleaved A/B, but the other
# tests of `ctest -j2` start and stop beside it and are no steady load (a
# same-build render once came out 1.65x slower, p = 0.012, under ctest -j2).
add_test(NAME nightly_ab COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/test_nightly_ab.py)
set_tests_properties(nightly_ab PROPERTIES ENVIRONMENT "RAPPIDS_BINARY_DIR=${PROJECT_BINARY_DIR}" TIMEOUT 600
                     LABELS integration RUN_SERIAL TRUE)
if(EXISTS ${PROJECT_SOURCE_DIR}/results/baselines/counts.json)
  add_test(NAME kernel_counts
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/kernel_counts.py check
                   --driver ${PROJECT_BINARY_DIR}/bench/rappids_counts)
  set_tests_properties(kernel_counts PROPERTIES TIMEOUT 900 LABELS reproducibility)
endif()
