// Google Benchmark kernels of the simulated vehicle (bench/sim):
//   BM_PhysicsStep   one 1 ms physics substep (motor lag, RK4 body, IMU, battery)
//   BM_ControlStep   one 100 Hz control update (estimate, adaptation, controller, mixer)
//   BM_ClosedLoopSecond  one simulated second of hover (100 control + 1000 physics steps)
#include <benchmark/benchmark.h>

#include "bench/sim/vehicle.hpp"

namespace rappids {
namespace {

RigidBodyState start_state() {
  RigidBodyState x;
  x.p_W = {0.0, 0.0, 1.0};
  return x;
}

void BM_PhysicsStep(benchmark::State& state) {
  const Vehicle pristine(VehicleConfig{}, 1, start_state());
  Vehicle v = pristine;
  ControlReference ref;
  ref.p_W = {0.0, 0.0, 1.0};
  v.step_control(ref, 0.0);
  std::int64_t n = 0;
  for (auto _ : state) {
    v.step_physics(1e-3);
    benchmark::DoNotOptimize(v.truth().p_W.data());
    if (++n % 2000 == 0) {  // keep the (uncontrolled) vehicle near hover
      state.PauseTiming();
      v = pristine;
      v.step_control(ref, 0.0);
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PhysicsStep);

void BM_ControlStep(benchmark::State& state) {
  Vehicle v(VehicleConfig{}, 1, start_state());
  ControlReference ref;
  ref.p_W = {0.5, -0.2, 1.3};
  ref.v_W = {1.0, 0.0, 0.0};
  ref.yaw = 0.3;
  double t = 0.0;
  for (auto _ : state) {
    v.step_control(ref, t);
    t += 0.01;
    benchmark::DoNotOptimize(v.motor_commands().data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ControlStep);

void BM_ClosedLoopSecond(benchmark::State& state) {
  const Vehicle pristine(VehicleConfig{}, 1, start_state());
  ControlReference ref;
  ref.p_W = {0.0, 0.0, 1.0};
  for (auto _ : state) {
    Vehicle v = pristine;
    for (int k = 0; k < 100; ++k) {
      v.step_control(ref, k * 0.01);
      v.step_physics(0.01);
    }
    benchmark::DoNotOptimize(v.truth().p_W.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosedLoopSecond)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rappids
