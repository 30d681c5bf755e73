// Depth rendering and scene building speed.
//   BM_RenderDepth/<rho x 100>/<branches 0|1>/<threads>: 640x480 D435i frames
//     along the default flight line of a generated forest (noise off); ms per
//     frame (wall clock) and Mrays/s.
//   BM_RenderDepthNoise: the same at rho 0.2 with stereo noise on.
//   BM_RenderDepthRough: rho 0.2, branches, rough ground.
//   BM_RenderDepthIsa/<0 sse2|1 avx2|2 avx512>: the cone kernel's ISA (same images).
//   BM_RenderDepthUnsplit: rho 0.2, branches, cones not split for the BVH.
//   BM_BuildScene/<rho x 100>/<branches>: generate_forest + EmbreeScene (BVH).
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "bench/micro/nightly_kernels.hpp"
#include "scenes/depth_camera.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest_generator.hpp"

namespace rappids {
namespace {

ForestSpec bench_spec(double rho, bool branches, bool rough = false) {
  ForestSpec spec;
  spec.density = rho;
  if (!branches) spec.branch_count = {0, 0};
  spec.rough_ground = rough;
  return spec;
}

void run_render(benchmark::State& state, const ForestSpec& spec, int threads, DepthNoise::Kind noise,
                const EmbreeSceneOptions& options = {}) {
  micro::RenderKernel kernel(spec, threads, noise, options);
  for (auto _ : state) {
    kernel.run_once();
    benchmark::DoNotOptimize(kernel.image().mm.data());
  }
  state.counters["Mrays/s"] = benchmark::Counter(kernel.rays_per_frame() * 1e-6 * static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
  state.counters["trees"] = static_cast<double>(kernel.trees());
  state.counters["cones"] = static_cast<double>(kernel.cones());
}

void BM_RenderDepth(benchmark::State& state) {
  run_render(state, bench_spec(state.range(0) / 100.0, state.range(1) != 0), static_cast<int>(state.range(2)),
             DepthNoise::Kind::kOff);
}
BENCHMARK(BM_RenderDepth)
    ->ArgNames({"rho_x100", "branches", "threads"})
    ->ArgsProduct({{5, 20, 50}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RenderDepthNoise(benchmark::State& state) {
  run_render(state, bench_spec(0.2, true), 1, DepthNoise::Kind::kStereo);
}
BENCHMARK(BM_RenderDepthNoise)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderDepthRough(benchmark::State& state) {
  run_render(state, bench_spec(0.2, true, true), 1, DepthNoise::Kind::kOff);
}
BENCHMARK(BM_RenderDepthRough)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderDepthIsa(benchmark::State& state) {
  EmbreeSceneOptions options;
  options.kernel_isa = std::vector<std::string>{"sse2", "avx2", "avx512"}.at(static_cast<std::size_t>(state.range(0)));
  try {
    const EmbreeDevice device;
    const EmbreeScene probe(SceneGeometry{}, device, options);
  } catch (const std::invalid_argument&) {
    state.SkipWithError("kernel ISA not supported by this CPU");
    return;
  }
  state.SetLabel(options.kernel_isa);
  run_render(state, bench_spec(0.2, true), 1, DepthNoise::Kind::kOff, options);
}
BENCHMARK(BM_RenderDepthIsa)->ArgName("isa")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderDepthUnsplit(benchmark::State& state) {  // cones not split into BVH segments
  EmbreeSceneOptions options;
  options.max_segment_length = 0.0;
  run_render(state, bench_spec(0.2, true), 1, DepthNoise::Kind::kOff, options);
}
BENCHMARK(BM_RenderDepthUnsplit)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BuildScene(benchmark::State& state) {
  const ForestSpec spec = bench_spec(state.range(0) / 100.0, state.range(1) != 0);
  const EmbreeDevice device;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const Forest forest = generate_forest(spec, seed++);
    const EmbreeScene scene(forest.geometry, device);
    benchmark::DoNotOptimize(scene.cone_segment_count());
  }
}
BENCHMARK(BM_BuildScene)
    ->ArgNames({"rho_x100", "branches"})
    ->ArgsProduct({{5, 20, 50}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rappids
