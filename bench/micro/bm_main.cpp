// The benchmark binary's main: Google Benchmark's own, plus the build's
// provenance in the JSON context (commit, compiler, flags, build type, CPU
// model), so that every result file says what was measured.
#include <benchmark/benchmark.h>

#include "bench/harness/provenance.hpp"
#include "rappids_build_info.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("rappids_git_commit", rappids::build_info::kGitCommit);
  benchmark::AddCustomContext("rappids_compiler", rappids::build_info::kCompiler);
  benchmark::AddCustomContext("rappids_compiler_flags", rappids::build_info::kCompilerFlags);
  benchmark::AddCustomContext("rappids_build_type", rappids::build_info::kBuildType);
  benchmark::AddCustomContext("cpu_model", rappids::cpu_model());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
