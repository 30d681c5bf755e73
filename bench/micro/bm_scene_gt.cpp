// Scene generation and ground-truth queries.
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/micro/nightly_kernels.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

// Arg: density in trees per 100 m^2 (5 -> rho = 0.05).
void BM_GenerateForest(benchmark::State& state) {
  ForestSpec spec;
  spec.density = static_cast<double>(state.range(0)) / 100.0;
  std::uint64_t seed = 0;
  std::size_t trees = 0;
  for (auto _ : state) {
    const Forest f = generate_forest(spec, seed++ % 16);
    trees += f.trees.size();
    benchmark::DoNotOptimize(f.geometry.cones.data());
  }
  state.counters["trees"] = benchmark::Counter(static_cast<double>(trees) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_GenerateForest)->Arg(5)->Arg(20)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_GenerateForestRoughGround(benchmark::State& state) {
  ForestSpec spec;
  spec.density = 0.2;
  spec.rough_ground = true;
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(generate_forest(spec, seed++ % 16).geometry.cones.data());
}
BENCHMARK(BM_GenerateForestRoughGround)->Unit(benchmark::kMicrosecond);

// Clearance at random flight-height points in a rho = 0.2 forest; arg 1 = rough ground.
void BM_Clearance(benchmark::State& state) {
  micro::ClearanceKernel kernel(state.range(0) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(kernel.run_once());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Clearance)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

// Swept sphere (radius 0.3 m) along a 3 s trajectory-like path at ~3 m/s
// through a rho = 0.2 forest (most paths end in a contact; counter contact_rate).
void BM_FirstContact(benchmark::State& state) {
  ForestSpec spec;
  spec.density = 0.2;
  const GroundTruth gt(generate_forest(spec, 1).geometry);
  struct Path { Eigen::Vector3d p0, v; double amp, w; };
  Rng rng(11);
  std::vector<Path> paths(64);
  for (auto& p : paths)
    p = {{rng.uniform(2.0, 20.0), rng.uniform(-6.0, 6.0), 1.2}, {3.0, rng.uniform(-0.5, 0.5), 0.0}, rng.uniform(0.2, 1.0), rng.uniform(0.5, 2.0)};
  std::size_t i = 0, contacts = 0;
  for (auto _ : state) {
    const Path& p = paths[i];
    const auto fn = [&p](double t) { return Eigen::Vector3d(p.p0 + t * p.v + Eigen::Vector3d(0.0, p.amp * std::sin(p.w * t), 0.0)); };
    const auto hit = gt.first_contact(fn, 0.0, 3.0, p.v.norm() + p.amp * p.w, 0.3);
    contacts += hit.has_value();
    i = (i + 1) & 63;
  }
  state.counters["contact_rate"] = benchmark::Counter(static_cast<double>(contacts) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_FirstContact)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rappids
