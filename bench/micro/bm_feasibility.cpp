// Micro-benchmarks of the per-candidate kernels that run before the collision
// check: building the primitive, input feasibility, velocity admissibility,
// and the root solvers they rely on. Each iteration handles one item of a
// fixed, seeded batch, so the time per iteration is the time per item.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench/micro/nightly_kernels.hpp"
#include "planners/input_feasibility.hpp"
#include "planners/polynomial_roots.hpp"
#include "planners/trajectory.hpp"
#include "planners/velocity_admissibility.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

constexpr std::size_t kBatch = micro::InputFeasibilityKernel::kBatch;

std::vector<micro::BoundaryConditions> batch_conditions() { return micro::feasibility_batch_conditions(); }
std::vector<Trajectory> batch_trajectories() { return micro::feasibility_batch_trajectories(); }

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
  micro::InputFeasibilityKernel kernel;
  std::size_t n = 0, feasible = 0;
  for (auto _ : state) {
    const auto r = kernel.run_once();
    feasible += r == InputFeasibility::kFeasible;
    ++n;
    benchmark::DoNotOptimize(r);
  }
  state.counters["feasible_frac"] = static_cast<double>(feasible) / static_cast<double>(n);
  if (micro::planted_extra_work_percent() > 0) state.SetLabel("planted extra work (test-only build)");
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
