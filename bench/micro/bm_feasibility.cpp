// Micro-benchmarks of the per-candidate kernels that run before the collision
// check: building the primitive, input feasibility, velocity admissibility,
// and the root solvers they rely on. Each iteration handles one item of a
// fixed, seeded batch, so the time per iteration is the time per item.
#include <benchmark/benchmark.h>

#include <vector>

#include "planners/input_feasibility.hpp"
#include "planners/polynomial_roots.hpp"
#include "planners/trajectory.hpp"
#include "planners/velocity_admissibility.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

constexpr std::size_t kBatch = 4096;  // power of two

struct BoundaryConditions {
  Eigen::Vector3d p0, v0, a0, pT;
  double T;
};

Eigen::Vector3d uniform_vec(Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

/// Candidates like the planner's, in the camera frame C (z forward): end
/// points 1.5..10 m ahead in a 60 degree cone, hover-ish start, T in [1, 3] s.
std::vector<BoundaryConditions> batch_conditions() {
  Rng rng(derive_seed({0xfea5, kBatch}));
  std::vector<BoundaryConditions> out;
  for (std::size_t i = 0; i < kBatch; ++i) {
    const double d = rng.uniform(1.5, 10.0);
    out.push_back({Eigen::Vector3d::Zero(), uniform_vec(rng, -1.0, 1.0) + Eigen::Vector3d(0, 0, 2),
                   uniform_vec(rng, -2.0, 2.0),
                   Eigen::Vector3d(rng.uniform(-0.6, 0.6) * d, rng.uniform(-0.45, 0.45) * d, d),
                   rng.uniform(1.0, 3.0)});
  }
  return out;
}

std::vector<Trajectory> batch_trajectories() {
  std::vector<Trajectory> out;
  for (const auto& b : batch_conditions()) out.emplace_back(b.p0, b.v0, b.a0, b.pT, b.T);
  return out;
}

// Gravity in C for a level camera looking along +x_W: y_C points down.
const Eigen::Vector3d kGravityC(0.0, 9.81, 0.0);

void BM_TrajectoryConstruct(benchmark::State& state) {
  const auto bcs = batch_conditions();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& b = bcs[i++ & (kBatch - 1)];
    Trajectory tr(b.p0, b.v0, b.a0, b.pT, b.T);
    benchmark::DoNotOptimize(tr);
  }
}
BENCHMARK(BM_TrajectoryConstruct);

void BM_InputFeasibility(benchmark::State& state) {
  const auto trs = batch_trajectories();
  const InputLimits lim;
  std::size_t i = 0, feasible = 0;
  for (auto _ : state) {
    const auto r = check_input_feasibility(trs[i++ & (kBatch - 1)], kGravityC, lim);
    feasible += r == InputFeasibility::kFeasible;
    benchmark::DoNotOptimize(r);
  }
  state.counters["feasible_frac"] = static_cast<double>(feasible) / static_cast<double>(i);
}
BENCHMARK(BM_InputFeasibility);

void BM_VelocityAdmissibility(benchmark::State& state) {
  // Expressed in W (camera looking along +x_W, level): the planner's usage.
  const Eigen::Matrix3d R_WC = (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  std::vector<Trajectory> trs;
  for (const auto& t : batch_trajectories()) trs.push_back(t.transformed(R_WC, Eigen::Vector3d::Zero()));
  const VelocityLimit lim;
  std::size_t i = 0, ok = 0;
  for (auto _ : state) {
    const bool r = velocity_admissible(trs[i++ & (kBatch - 1)], lim);
    ok += r;
    benchmark::DoNotOptimize(r);
  }
  state.counters["admissible_frac"] = static_cast<double>(ok) / static_cast<double>(i);
}
BENCHMARK(BM_VelocityAdmissibility);

template <int kDegree>
void BM_SolvePolynomial(benchmark::State& state) {
  Rng rng(derive_seed({0x5017e, kDegree}));
  std::vector<double> c(kBatch * 5);
  for (auto& x : c) x = rng.normal();
  std::size_t i = 0;
  double roots[4];
  for (auto _ : state) {
    const double* k = &c[(i++ & (kBatch - 1)) * 5];
    int n = 0;
    if constexpr (kDegree == 2) n = solve_quadratic(k[0], k[1], k[2], roots);
    if constexpr (kDegree == 3) n = solve_cubic(k[0], k[1], k[2], k[3], roots);
    if constexpr (kDegree == 4) n = solve_quartic(k[0], k[1], k[2], k[3], k[4], roots);
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(roots);
  }
}
BENCHMARK_TEMPLATE(BM_SolvePolynomial, 2)->Name("BM_SolveQuadratic");
BENCHMARK_TEMPLATE(BM_SolvePolynomial, 3)->Name("BM_SolveCubic");
BENCHMARK_TEMPLATE(BM_SolvePolynomial, 4)->Name("BM_SolveQuartic");

}  // namespace
}  // namespace rappids
