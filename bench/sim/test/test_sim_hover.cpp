// Hover at 1 m for 60 s on a battery small enough to sag clearly: with
// thrust adaptation kv+km the altitude stays within 5 cm; with it off the
// altitude error is much larger (the PD loop has no integral, so the thrust
// the model misses shows up as a steady altitude offset).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "bench/sim/test/sim_test_support.hpp"

namespace rappids {
namespace {

struct HoverResult {
  double max_alt_error = 0.0;    // [m], after the first 0.5 s
  double max_xy_error = 0.0;     // [m]
  double v_start = 0.0, v_end = 0.0;
  double u_start = 0.0, u_end = 0.0;  // mean motor command
  double k_V_end = 0.0, k_M_end = 0.0;
};

HoverResult hover(ThrustAdaptationMode mode, double seconds) {
  VehicleConfig cfg;
  cfg.adaptation.mode = mode;
  cfg.battery.capacity_Ah = 1.0;  // so that 60 s of hover sag the pack by ~1.3 V
  const Eigen::Vector3d p_ref(0.0, 0.0, 1.0);
  Vehicle v(cfg, 7, sim_test::hover_state(p_ref));
  HoverResult r;
  r.v_start = v.battery_voltage();
  auto mean_u = [](const Vehicle& veh) {
    double s = 0.0;
    for (double u : veh.motor_commands()) s += u;
    return s / kMotorCount;
  };
  bool first = true;
  ControlReference ref;
  ref.p_W = p_ref;
  sim_test::fly(v, seconds, [&](double) { return ref; }, [&](const Vehicle& veh, double t) {
    if (first) { r.u_start = mean_u(veh); first = false; }
    if (t < 0.5) return;
    r.max_alt_error = std::max(r.max_alt_error, std::abs(veh.truth().p_W.z() - p_ref.z()));
    r.max_xy_error = std::max(r.max_xy_error, (veh.truth().p_W - p_ref).head<2>().norm());
  });
  r.v_end = v.battery_voltage();
  r.u_end = mean_u(v);
  r.k_V_end = v.k_V();
  r.k_M_end = v.k_M();
  return r;
}

void print(const char* name, const HoverResult& r) {
  std::printf("hover %-6s: max |z err| = %.4f m, max xy err = %.4f m, V %.3f -> %.3f V, u %.4f -> %.4f, k_V %.4f, k_M %.4f\n",
              name, r.max_alt_error, r.max_xy_error, r.v_start, r.v_end, r.u_start, r.u_end, r.k_V_end, r.k_M_end);
}

TEST(SimHover, AdaptationKeepsAltitudeWhileBatterySags) {
  const HoverResult with = hover(ThrustAdaptationMode::kKvKm, 60.0);
  const HoverResult off = hover(ThrustAdaptationMode::kOff, 60.0);
  const HoverResult kv = hover(ThrustAdaptationMode::kKv, 60.0);
  print("kv+km", with);
  print("kv", kv);
  print("off", off);
  // The battery really sagged, and the hover command rose to compensate.
  EXPECT_GT(with.v_start - with.v_end, 1.0);
  EXPECT_GT(with.u_end - with.u_start, 0.03);
  EXPECT_LT(with.max_alt_error, 0.05);
  EXPECT_LT(with.max_xy_error, 0.05);
  EXPECT_GE(off.max_alt_error, 2.0 * with.max_alt_error);
  EXPECT_GT(off.max_alt_error, 0.05);
  // kv alone helps but leaves part of the sag (see thrust_adaptation.hpp).
  EXPECT_LT(kv.max_alt_error, off.max_alt_error);
}

TEST(SimHover, KmRemovesAnUnmodelledThrustError) {
  // Motors 8 % weaker than the nominal fit: k_V cannot know, k_M must learn it.
  VehicleConfig cfg;
  cfg.motor.true_thrust_scale = 0.92;
  cfg.imu.accel_bias_sigma = 0.0;  // a z bias b would bias k_M by ~b / g
  const Eigen::Vector3d p_ref(0.0, 0.0, 1.0);
  Vehicle v(cfg, 3, sim_test::hover_state(p_ref));
  ControlReference ref;
  ref.p_W = p_ref;
  double late_err = 0.0;
  sim_test::fly(v, 15.0, [&](double) { return ref; }, [&](const Vehicle& veh, double t) {
    if (t > 10.0) late_err = std::max(late_err, std::abs(veh.truth().p_W.z() - p_ref.z()));
  });
  const double K_true = cfg.motor.true_gain(v.battery_voltage());
  std::printf("unmodelled 0.92: K = k_V k_M = %.4f x %.4f = %.4f, true %.4f; late |z err| %.4f m\n", v.k_V(), v.k_M(),
              v.thrust_gain(), K_true, late_err);
  EXPECT_NEAR(v.thrust_gain(), K_true, 0.02 * K_true);
  EXPECT_LT(v.k_M(), 0.97);
  EXPECT_LT(late_err, 0.02);
}

}  // namespace
}  // namespace rappids
