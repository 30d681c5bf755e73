// Pyramid collision checking and planning speed on the original RAPPIDS
// benchmark's synthetic scenes: 640x480 (f = 386 px), background 65.535 m,
// two 0.2 m wide endless strips at random depths 1.5-3 m through random
// points of the image diagonal at random angles (later strips drawn over
// earlier ones, as in the original); initial velocity x, y in [-1, 1] m/s,
// z (forward) in [0, 4] m/s, acceleration y in [-5, 5] m/s^2, gravity
// (0, 9.81, 0); planning radius 0.46 m, min check distance 1 m, image
// margin f * 0.26 m / 1 m (the original's physical radius), thrust 0-30
// m/s^2, 20 rad/s, no velocity limit; candidates over the whole image at
// 1.5-3 m, 2-3 s; exploration along z.
//   BM_InflatePyramid: time per inflation at the deepest points of candidate
//     sections (first inflation of a frame includes the per-frame block
//     minima); counter success = fraction that made a pyramid.
//   BM_CollisionCheck/<image scale>: per frame 10000 candidates checked
//     (pyramid making capped at 1.81 ms per frame as in the original test);
//     ns_per_check: a second pass over them against the frame's pyramids,
//     none made (the original's metric excluded pyramid making);
//     ns_per_check_first_pass: the first pass, making pyramids included;
//     both thread CPU time; pyramids = pyramids per frame.
//     Args: image scale-down (4: 160x120), pyramid cap per frame (0: none;
//     9 is what the original made per frame within its time cap).
//   BM_PlanFrame/<budget us>/<stage times on>: one planner run per frame with
//     a wall-time budget; trajectories = candidates evaluated per frame
//     (mean), collision_checks = candidates that reached the collision check.
//   BM_PlanFrameEager: the same, but every candidate's trajectory is built
//     before its cost is computed (as in the original code).
//   BM_ForestFalseAlarms/<setting 0 = A, 1 = B>/<frames>: issue 12's
//     false-alarm study (far_check_config: forest-line frames, 300
//     trajectories each, occlusion-aware brute-force truth), one iteration:
//     far_cap<N> / far_inf / far_1.81ms / far_5ms = conservative / truly
//     free per cap or budget, unsafe = trajectories called free that are not
//     (all caps and budgets), pyr_cap8 / pyr_inf = pyramids per frame, and
//     the original code's figures from the issue (orig_far_cap8,
//     orig_far_inf, orig_pyr_inf; all 54 frames).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <vector>

#include "bench/harness/monte_carlo_check.hpp"
#include "planners/collision_checker.hpp"
#include "planners/depth_monotonic.hpp"
#include "planners/planner.hpp"
#include "scenes/camera_model.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

constexpr int kScenes = 64;

PinholeIntrinsics bench_camera(int scale_down = 1) {
  PinholeIntrinsics K;
  K.width = 640 / scale_down;
  K.height = 480 / scale_down;
  K.fx = K.fy = 386.0 / scale_down;
  K.cx = K.width / 2.0;
  K.cy = K.height / 2.0;
  return K;
}

struct Scene {
  DepthImage img;
  Eigen::Vector3d v0, a0;
};

std::vector<Scene> make_scenes(const PinholeIntrinsics& K) {
  Rng rng(derive_seed({0xbe9c, static_cast<std::uint64_t>(K.width)}));
  std::vector<Scene> out;
  for (int s = 0; s < kScenes; ++s) {
    Scene sc;
    sc.img = DepthImage(K.width, K.height);
    std::fill(sc.img.mm.begin(), sc.img.mm.end(), 0xFFFF);
    for (int j = 0; j < 2; ++j) {
      const double cu = static_cast<double>(rng.below(K.width));
      const double cv = static_cast<double>(K.height) / K.width * cu;
      const double depth = rng.uniform(1.5, 3.0);
      const double half = 0.5 * K.fx * 0.2 / depth;
      const double th = rng.uniform(0.0, M_PI);
      const double nx = -std::sin(th), ny = std::cos(th);
      const auto mm = static_cast<std::uint16_t>(depth * 1000.0);
      for (int y = 0; y < K.height; ++y)
        for (int x = 0; x < K.width; ++x)
          if (std::abs((x - cu) * nx + (y - cv) * ny) <= half) sc.img.at(x, y) = mm;
    }
    sc.v0 = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 4));
    sc.a0 = Eigen::Vector3d(0, -rng.uniform(-5, 5), 0);
    out.push_back(std::move(sc));
  }
  return out;
}

const std::vector<Scene>& scenes(int scale_down) {
  static const std::vector<Scene> s1 = make_scenes(bench_camera(1));
  static const std::vector<Scene> s4 = make_scenes(bench_camera(4));
  return scale_down == 4 ? s4 : s1;
}

CollisionCheckerConfig bench_collision(const PinholeIntrinsics& /*K*/) {
  CollisionCheckerConfig c;
  c.planning_radius = 0.46;
  c.min_check_distance = 1.0;
  c.fov_clearance = 0.26;
  return c;
}

std::vector<Trajectory> candidates(const PinholeIntrinsics& K, const Scene& sc, Rng& rng, int n) {
  std::vector<Trajectory> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d pT = K.back_project(rng.uniform(0, K.width), rng.uniform(0, K.height), rng.uniform(1.5, 3.0));
    out.emplace_back(Eigen::Vector3d::Zero(), sc.v0, sc.a0, pT, rng.uniform(2.0, 3.0));
  }
  return out;
}

void BM_InflatePyramid(benchmark::State& state) {
  const PinholeIntrinsics K = bench_camera(1);
  const auto& sc = scenes(1);
  // Deepest points of candidate trajectories (their end sections).
  std::vector<std::vector<Eigen::Vector3d>> points(kScenes);
  Rng rng(17);
  for (int s = 0; s < kScenes; ++s)
    for (const Trajectory& t : candidates(K, sc[s], rng, 16)) points[s].push_back(t.position(t.duration()));
  PyramidInflater inf(bench_collision(K).inflation_params());
  long n = 0, ok = 0;
  int s = 0;
  for (auto _ : state) {
    inf.reset(sc[s].img, K);
    for (const auto& p : points[s]) {
      Pyramid P;
      ok += inf.inflate(p, P);
      ++n;
    }
    benchmark::ClobberMemory();
    s = (s + 1) % kScenes;
  }
  state.SetItemsProcessed(n);
  state.counters["success"] = static_cast<double>(ok) / n;
  state.counters["us_per_inflation"] =
      benchmark::Counter(static_cast<double>(n) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_InflatePyramid)->Unit(benchmark::kMicrosecond);

double thread_cpu_ns() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e9 + ts.tv_nsec;
}

void BM_CollisionCheck(benchmark::State& state) {
  const int scale = static_cast<int>(state.range(0));
  const PinholeIntrinsics K = bench_camera(scale);
  const auto& sc = scenes(scale);
  std::vector<std::vector<Trajectory>> trajs(kScenes);
  Rng rng(23);
  for (int s = 0; s < kScenes; ++s) trajs[s] = candidates(K, sc[s], rng, 10000);
  CollisionCheckerConfig cfg = bench_collision(K);
  cfg.pyramid_time_budget_s = 0.00181;
  if (state.range(1) > 0) cfg.max_pyramids = static_cast<int>(state.range(1));
  PyramidCollisionChecker cc(cfg);
  double first_ns = 0, frozen_ns = 0;
  long n = 0, pyramids = 0, frames = 0, free = 0;
  int s = 0;
  for (auto _ : state) {
    cc.reset(sc[s].img, K);
    // Pass 1: pyramids are made as needed (thread CPU time, all included).
    double t0 = thread_cpu_ns();
    for (const Trajectory& t : trajs[s]) free += cc.is_collision_free(t);
    first_ns += thread_cpu_ns() - t0;
    // Pass 2: the same trajectories against the frame's pyramids, no new ones.
    cc.set_inflation_enabled(false);
    t0 = thread_cpu_ns();
    for (const Trajectory& t : trajs[s]) benchmark::DoNotOptimize(cc.is_collision_free(t));
    frozen_ns += thread_cpu_ns() - t0;
    n += static_cast<long>(trajs[s].size());
    pyramids += cc.stats().pyramids_built;
    ++frames;
    s = (s + 1) % kScenes;
  }
  state.counters["ns_per_check"] = frozen_ns / n;
  state.counters["ns_per_check_first_pass"] = first_ns / n;
  state.counters["pyramids"] = static_cast<double>(pyramids) / frames;
  state.counters["free"] = static_cast<double>(free) / n;
}
BENCHMARK(BM_CollisionCheck)->Args({1, 0})->Args({1, 9})->Args({4, 0})->Unit(benchmark::kMillisecond);

// Exploration utility that asks for the trajectory, so that every candidate
// is built before its cost is known (as the original RAPPIDS code does).
class EagerExploration : public ExplorationUtility {
 public:
  bool needs_trajectory() const override { return true; }
};

void run_plan_frame(benchmark::State& state, bool eager) {
  const PinholeIntrinsics K = bench_camera(1);
  const auto& sc = scenes(1);
  StrategyRegistry registry = make_builtin_strategy_registry();
  registry.register_utility("eager-exploration", [](const StrategyParams&) {
    return std::unique_ptr<Utility>(new EagerExploration());
  });
  PlannerConfig cfg;
  cfg.sampler = "full-fov";
  cfg.sampler_params = StrategyParams{{"d_min", 1.5}, {"d_max", 3.0}, {"T_min", 2.0}, {"T_max", 3.0}};
  cfg.utility = eager ? "eager-exploration" : "exploration";
  cfg.input_limits.f_min = 0.0;
  cfg.input_limits.f_max = 30.0;
  cfg.input_limits.w_max = 20.0;
  cfg.velocity_limit.enabled = false;
  cfg.collision = bench_collision(K);
  cfg.budget.max_candidates = -1;
  cfg.budget.max_time_s = static_cast<double>(state.range(0)) * 1e-6;
  cfg.measure_stage_times = state.range(1) != 0;
  Planner planner(cfg, registry);
  PlannerInput in;
  in.intrinsics = K;
  in.goal_C = Eigen::Vector3d(0, 0, 1000);
  in.gravity_C = Eigen::Vector3d(0, 9.81, 0);
  long n = 0, frames = 0, found = 0, pyramids = 0, failed = 0;
  double inflate_s = 0;
  StatusCounts st;
  int s = 0;
  for (auto _ : state) {
    in.depth = &sc[s].img;
    in.v0_C = sc[s].v0;
    in.a0_C = sc[s].a0;
    in.seed = static_cast<std::uint64_t>(frames);
    const PlanResult r = planner.plan(in);
    n += r.candidates;
    found += r.found() ? 1 : 0;
    pyramids += r.pyramids_built;
    st += r.status;
    failed += planner.collision_checker().stats().inflation_failures;
    inflate_s += r.times.pyramid_s;
    ++frames;
    s = (s + 1) % kScenes;
  }
  state.counters["trajectories"] = static_cast<double>(n) / frames;
  state.counters["found"] = static_cast<double>(found) / frames;
  state.counters["pyramids"] = static_cast<double>(pyramids) / frames;
  state.counters["collision_checks"] = static_cast<double>(st.in_collision + st.collision_free) / frames;
  state.counters["failed_inflations"] = static_cast<double>(failed) / frames;
  state.counters["inflate_ms"] = inflate_s * 1e3 / frames;
}
void BM_PlanFrame(benchmark::State& state) { run_plan_frame(state, false); }
void BM_PlanFrameEager(benchmark::State& state) { run_plan_frame(state, true); }
BENCHMARK(BM_PlanFrame)
    ->Args({1000, 1})
    ->Args({1900, 1})
    ->Args({2000, 1})
    ->Args({5000, 1})
    ->Args({5100, 1})
    ->Args({9700, 1})
    ->Args({10000, 1})
    ->Args({10000, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanFrameEager)->Args({1900, 1})->Args({5100, 1})->Args({9700, 1})->Unit(benchmark::kMillisecond);

void BM_ForestFalseAlarms(benchmark::State& state) {
  const bool a = state.range(0) == 0;
  const MonteCarloCheckConfig cfg = far_check_config(a ? "A" : "B", static_cast<int>(state.range(1)));
  ConservativenessCheckResult r;
  for (auto _ : state) r = run_conservativeness_check(CheckSceneSource::kForestLine, cfg);
  long unsafe = 0;
  for (const ConservativenessCapResult& c : r.caps) {
    unsafe += c.occlusion.false_free;
    double pyr = 0;
    for (double p : c.pyramids) pyr += p;
    pyr /= static_cast<double>(std::max<std::size_t>(1, c.pyramids.size()));
    std::string name = c.pyramid_time_budget_s > 0 ? (c.pyramid_time_budget_s < 2e-3 ? "1.81ms" : "5ms")
                       : c.max_pyramids < 0        ? "inf"
                                                   : "cap" + std::to_string(c.max_pyramids);
    state.counters["far_" + name] = c.occlusion.share_of_free_called_collision();
    if (name == "cap8" || name == "inf") state.counters["pyr_" + name] = pyr;
  }
  state.counters["unsafe"] = static_cast<double>(unsafe);
  state.counters["orig_far_cap8"] = a ? 0.409 : 0.421;
  state.counters["orig_far_inf"] = a ? 0.243 : 0.329;
  state.counters["orig_pyr_inf"] = a ? 35 : 20;
}
BENCHMARK(BM_ForestFalseAlarms)->Args({0, 18})->Args({1, 18})->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace rappids
