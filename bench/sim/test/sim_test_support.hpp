#pragma once
// Shared helpers for the bench/sim tests: closed-loop stepping at 100 Hz
// control / 1 kHz physics, and a minimum-jerk rest-to-rest reference.
#include <cmath>

#include "bench/sim/vehicle.hpp"

namespace rappids::sim_test {

/// Rest-to-rest minimum-jerk motion from p0 to p1 in T (computed here, not
/// with planners/): s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5.
inline ControlReference min_jerk(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double T, double t) {
  const double tau = std::clamp(t / T, 0.0, 1.0);
  const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
  const double ds = 30.0 * tau * tau * (1.0 - 2.0 * tau + tau * tau) / T;
  const double dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau * tau) / (T * T);
  const double ddds = 60.0 * (1.0 - 6.0 * tau + 6.0 * tau * tau) / (T * T * T);
  const Eigen::Vector3d d = p1 - p0;
  ControlReference r;
  r.p_W = p0 + s * d;
  const bool moving = t > 0.0 && t < T;
  r.v_W = ds * d;
  r.a_W = dds * d;
  r.j_W = moving ? Eigen::Vector3d(ddds * d) : Eigen::Vector3d::Zero();
  return r;
}

/// Runs `duration` seconds of closed loop: at every control tick k (t = k
/// control_dt) calls step_control(ref(t), t), then `observe(vehicle, t)`
/// after each physics step of control_dt.
template <class RefFn, class ObserveFn>
void fly(Vehicle& v, double duration, RefFn&& ref, ObserveFn&& observe) {
  const double dt = v.config().control_dt_s;
  const int steps = static_cast<int>(std::llround(duration / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    v.step_control(ref(t), t);
    v.step_physics(dt);
    observe(v, (k + 1) * dt);
  }
}

inline RigidBodyState hover_state(const Eigen::Vector3d& p_W) {
  RigidBodyState x;
  x.p_W = p_W;
  return x;
}

}  // namespace rappids::sim_test
