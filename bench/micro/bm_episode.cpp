// The whole closed loop (render + plan + control + physics + ground truth):
// frames per second of simulated flight and the CPU time per stage, at the
// paper's settings (640x480, 30 Hz camera, 100 Hz control, 1 kHz physics,
// 1000 candidates), one episode of a 30 m flight per iteration.
#include <benchmark/benchmark.h>

#include "bench/harness/episode.hpp"
#include "bench/harness/variant.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec.hpp"

namespace rappids {
namespace {

void BM_EpisodeLoop(benchmark::State& state) {
  ForestSpec spec;
  spec.density = static_cast<double>(state.range(0)) / 100.0;
  const EmbreeDevice device;
  const World world(generate_forest(spec, 5), device);
  const StrategyRegistry registry = make_builtin_strategy_registry();
  const EpisodeConfig config = paper_variant().apply(EpisodeConfig{});
  EpisodeStageTimes stages;
  EpisodeOptions options;
  options.measure_stage_times = true;
  double sim_time = 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    EpisodeIdentity id;
    id.episode_seed = seed++;
    const EpisodeOutput out = run_episode(world, config, id, registry, options);
    sim_time += out.record.end_time_s;
    stages += out.stage_times;
    benchmark::DoNotOptimize(out.record.path_length_m);
  }
  const double n = static_cast<double>(stages.frames);
  state.counters["frames"] = benchmark::Counter(n, benchmark::Counter::kIsRate);  // frames per CPU second
  state.counters["sim_s_per_s"] = benchmark::Counter(sim_time, benchmark::Counter::kIsRate);
  state.counters["render_ms/frame"] = 1e3 * stages.render_s / n;
  state.counters["plan_ms/frame"] = 1e3 * stages.plan_s / n;
  state.counters["control_ms/frame"] = 1e3 * stages.control_s / n;
  state.counters["physics_ms/frame"] = 1e3 * stages.physics_s / n;
  state.counters["truth_ms/frame"] = 1e3 * stages.ground_truth_s / n;
}
BENCHMARK(BM_EpisodeLoop)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->Iterations(3);

}  // namespace
}  // namespace rappids
