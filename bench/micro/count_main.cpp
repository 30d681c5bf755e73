// rappids_counts: runs each nightly kernel (nightly_kernels.hpp) a fixed
// number of times, so that its instruction count under Valgrind is exact and
// the same on every machine of this architecture. scripts/kernel_counts.py
// runs it under callgrind (--instr-atstart=no): per kernel the set-up runs
// uninstrumented, one warm-up unit runs instrumented but not counted, then
// the counted units; the counts are dumped under the kernel's name (a
// callgrind client request; the requests do nothing outside Valgrind).
//
//   rappids_counts [--list] [REGEX]
//
// Prints one line per kernel run: `<name> <units>` (units: the count divides
// by this). Kernel names are the Google Benchmark run names without the
// time suffix. RenderDepth counts one frame; the others one unit per
// item of their batch. Differences from the timed kernels, for determinism and speed:
// BM_CollisionCheck has no pyramid time budget (the cap, if any, stays),
// 2 scenes of 1000 candidates; its counted unit is one check of pass 2.
// (Hardware counters would be the natural source of such counts; these
// virtual machines expose none: `perf stat -e instructions` says
// <not supported>.)
#include <valgrind/callgrind.h>

#include <cstdio>
#include <functional>
#include <regex>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/micro/nightly_kernels.hpp"

namespace rappids::micro {
namespace {

/// One counted kernel: make_and_run(units) sets it up (uncounted) and counts
/// `units` units of its work with count().
struct CountedKernel {
  std::string name;
  long units;
  std::function<void(long units)> make_and_run;
};

/// Runs `units` of (prepare, run) after one warm-up, counting only run().
void count(const std::string& name, long units, const std::function<void()>& prepare,
           const std::function<void()>& run) {
  CALLGRIND_START_INSTRUMENTATION;
  prepare();
  run();  // warm-up: instrumented (caches warm), not counted
  CALLGRIND_ZERO_STATS;
  for (long i = 0; i < units; ++i) {
    CALLGRIND_TOGGLE_COLLECT;
    prepare();
    CALLGRIND_TOGGLE_COLLECT;
    run();
  }
  CALLGRIND_DUMP_STATS_AT(name.c_str());
  CALLGRIND_STOP_INSTRUMENTATION;
}

std::vector<CountedKernel> kernels() {
  std::vector<CountedKernel> out;
  for (int rho : {5, 20, 50})
    for (int branches : {0, 1}) {
      const std::string name = "BM_RenderDepth/rho_x100:" + std::to_string(rho) +
                               "/branches:" + std::to_string(branches) + "/threads:1";
      out.push_back({name, 1, [rho, branches, name](long units) {
                       ForestSpec spec;
                       spec.density = rho / 100.0;
                       if (branches == 0) spec.branch_count = {0, 0};
                       RenderKernel k(spec, 1, DepthNoise::Kind::kOff);
                       count(name, units, [] {}, [&k] {
                         k.run_once();
                         benchmark::DoNotOptimize(k.image().mm.data());
                       });
                     }});
    }
  for (const auto& [scale, cap] : std::vector<std::pair<int, int>>{{1, 0}, {1, 9}, {4, 0}}) {
    const std::string name = "BM_CollisionCheck/" + std::to_string(scale) + "/" + std::to_string(cap);
    CollisionCheckKernel::Options o;
    o.scale_down = scale;
    o.max_pyramids = cap > 0 ? cap : -1;
    o.pyramid_time_budget_s = -1;
    o.scenes = 2;
    o.candidates = 1000;
    out.push_back({name, 2L * o.candidates, [o, name](long units) {
                     CollisionCheckKernel k(o);
                     long free = 0;
                     // One counted run = one frame's pass 2 (candidates checks).
                     count(name, units / o.candidates, [&] { free += k.begin_frame(); },
                           [&] { free += k.check_frame(); });
                     benchmark::DoNotOptimize(free);
                   }});
  }
  out.push_back({"BM_InputFeasibility", static_cast<long>(InputFeasibilityKernel::kBatch), [](long units) {
                   InputFeasibilityKernel k;
                   count("BM_InputFeasibility", units, [] {}, [&k] { benchmark::DoNotOptimize(k.run_once()); });
                 }});
  for (int rough : {0, 1}) {
    const std::string name = "BM_Clearance/" + std::to_string(rough);
    out.push_back({name, static_cast<long>(ClearanceKernel::kPoints), [rough, name](long units) {
                     ClearanceKernel k(rough != 0);
                     count(name, units, [] {}, [&k] { benchmark::DoNotOptimize(k.run_once()); });
                   }});
  }
  return out;
}

}  // namespace
}  // namespace rappids::micro

int main(int argc, char** argv) {
  bool list = false;
  std::string filter = ".*";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--list") {
      list = true;
    } else if (a == "-h" || a == "--help") {
      std::printf("usage: rappids_counts [--list] [REGEX]\n");
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "rappids_counts: unknown option '%s'\n", a.c_str());
      return 2;
    } else {
      filter = a;
    }
  }
  std::regex re;
  try {
    re = std::regex(filter);
  } catch (const std::regex_error& e) {
    std::fprintf(stderr, "rappids_counts: bad REGEX '%s': %s\n", filter.c_str(), e.what());
    return 2;
  }
  for (const auto& k : rappids::micro::kernels()) {
    if (!std::regex_search(k.name, re)) continue;
    if (!list) k.make_and_run(k.units);
    std::printf("%s %ld\n", k.name.c_str(), k.units);
    std::fflush(stdout);
  }
  return 0;
}
