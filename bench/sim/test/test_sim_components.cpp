// Unit checks of the vehicle's parts against closed forms: thrust curve and
// its inverse, the open-loop ESC voltage law, the motor lag, the battery
// (OCV table, P = V I, coulomb counting), momentum-theory power, the hover
// fit and k_V / k_M, the mixer, the yaw policy and the flat-plate drag.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "bench/sim/battery.hpp"
#include "bench/sim/mixer.hpp"
#include "bench/sim/motor.hpp"
#include "bench/sim/thrust_adaptation.hpp"
#include "bench/sim/vehicle_params.hpp"
#include "bench/sim/yaw_policy.hpp"

namespace rappids {
namespace {

TEST(ThrustCurve, CommandInvertsThrust) {
  const ThrustCurve c;
  for (double K : {0.8, 1.0, 1.25})
    for (double u = 0.0; u <= 1.0; u += 0.05) {
      if (c.thrust(u, K) < 0.0) continue;  // below the dead band, the inverse clamps
      EXPECT_NEAR(c.command(c.thrust(u, K), K), u, 1e-12) << "u " << u << " K " << K;
    }
  EXPECT_EQ(c.command(1e3, 1.0), 1.0);
  EXPECT_EQ(c.command(-1.0, 1.0), 0.0);
}

TEST(Motor, VoltageLawAndThrustToWeight) {
  const MotorParams p;
  const VehicleParams v;
  EXPECT_DOUBLE_EQ(p.true_gain(p.reference_voltage_V), 1.0);
  EXPECT_NEAR(p.true_gain(14.0), (14.0 / 16.0) * (14.0 / 16.0), 1e-15);
  const double tw = kMotorCount * p.curve.thrust(1.0, 1.0) / (v.mass_kg * v.gravity_m_s2);
  EXPECT_GT(tw, 2.4);
  EXPECT_LT(tw, 2.6);
  // Hover needs more command at a lower voltage (the open-loop ESC effect).
  const double f_h = v.mass_kg * v.gravity_m_s2 / kMotorCount;
  EXPECT_GT(model_hover_command(p, f_h, 14.5), model_hover_command(p, f_h, 16.5) + 0.05);
}

TEST(Motor, FirstOrderLagIsExact) {
  MotorParams p;
  MotorSet m(p);
  m.set_commands({0.6, 0.6, 0.6, 0.6});
  const MotorArray target = m.steady_thrusts(16.0);
  EXPECT_NEAR(target[0], p.curve.thrust(0.6, 1.0), 1e-12);
  const MotorArray after_tau = m.thrusts_after(p.time_constant_s, target);
  EXPECT_NEAR(after_tau[0], target[0] * (1.0 - std::exp(-1.0)), 1e-12);
  MotorSet a = m, b = m;
  a.advance(0.004, target);
  a.advance(0.006, target);
  b.advance(0.010, target);
  EXPECT_NEAR(a.thrusts()[2], b.thrusts()[2], 1e-12);
}

TEST(Motor, PowerIsMomentumTheoryAndRotorFrequencyIsPropLaw) {
  const MotorParams p;
  const VehicleParams v;
  MotorSet m(p);
  const double f = 6.0;
  m.set_thrusts({f, f, f, f});
  const double A = M_PI * 0.229 * 0.229 / 4.0;
  EXPECT_NEAR(m.electrical_power_W(1.225, A), 4.0 * std::pow(f, 1.5) / std::sqrt(2.0 * 1.225 * A) / 0.5, 1e-9);
  const double n = std::sqrt(f / (p.thrust_coefficient * 1.225 * std::pow(0.229, 4)));
  EXPECT_NEAR(m.mean_rotor_frequency_hz(1.225, v.prop_diameter_m), n, 1e-9);
  EXPECT_GT(n, 80.0);  // a 9-inch prop at hover: ~130 Hz
  EXPECT_LT(n, 200.0);
}

TEST(Battery, OcvTableAndCurrentSolveAndCoulombCounting) {
  BatteryParams p;
  EXPECT_DOUBLE_EQ(p.open_circuit_voltage(1.0), 16.8);
  EXPECT_DOUBLE_EQ(p.open_circuit_voltage(0.0), 14.0);
  EXPECT_NEAR(p.open_circuit_voltage(0.45), 0.5 * (15.25 + 15.4), 1e-12);
  EXPECT_DOUBLE_EQ(p.open_circuit_voltage(2.0), 16.8);  // clamped
  Battery b(p);
  b.set_load(400.0);
  // P = V_t I and V_t = OCV - R I.
  EXPECT_NEAR(b.terminal_voltage_V() * b.current_A(), 400.0 + p.auxiliary_power_W, 1e-9);
  EXPECT_NEAR(b.terminal_voltage_V(), 16.8 - p.internal_resistance_ohm * b.current_A(), 1e-12);
  EXPECT_FALSE(b.overloaded());
  // Flat OCV and no resistance: I = P / V and SoC falls linearly.
  BatteryParams flat;
  flat.ocv_soc = {0.0, 1.0};
  flat.ocv_volts = {15.0, 15.0};
  flat.internal_resistance_ohm = 0.0;
  flat.auxiliary_power_W = 0.0;
  flat.capacity_Ah = 2.0;
  Battery c(flat);
  for (int k = 0; k < 1000; ++k) c.draw(300.0, 0.1);
  EXPECT_NEAR(c.soc(), 1.0 - (300.0 / 15.0) * 100.0 / (3600.0 * 2.0), 1e-12);
  // Overload: beyond OCV^2 / 4R the current is clamped and flagged.
  Battery d(p);
  d.set_load(1e6);
  EXPECT_TRUE(d.overloaded());
  EXPECT_NEAR(d.current_A(), 16.8 / (2.0 * p.internal_resistance_ohm), 1e-9);
}

TEST(ThrustAdaptation, HoverFitAndKv) {
  const MotorParams motor;
  const VehicleParams v;
  ThrustAdaptationConfig cfg;
  ThrustAdaptation ta(cfg, motor, v.mass_kg, v.gravity_m_s2);
  const double f_h = v.mass_kg * v.gravity_m_s2 / kMotorCount;
  // The affine fit is close to the model's hover command over the fit range
  // (the model is ~1/V, so not exactly affine) and falls with voltage.
  double max_res = 0.0;
  for (double V = cfg.fit_voltage_min_V; V <= cfg.fit_voltage_max_V; V += 0.1)
    max_res = std::max(max_res, std::abs(ta.hover_fit()(V) - model_hover_command(motor, f_h, V)));
  EXPECT_LT(max_res, 0.01);  // measured 0.0058
  EXPECT_LT(ta.hover_fit().slope, 0.0);
  ta.update_voltage(motor.reference_voltage_V);
  EXPECT_NEAR(ta.k_V(), 1.0, 1e-12);
  ta.update_voltage(14.5);
  const double kv = ta.k_V();
  EXPECT_NEAR(kv, ta.hover_fit()(16.0) / ta.hover_fit()(14.5), 1e-12);
  // Direction right, magnitude short of the true gain ratio (documented).
  EXPECT_LT(kv, 1.0);
  EXPECT_GT(kv, motor.true_gain(14.5));
  // Off mode: K stays 1.
  cfg.mode = ThrustAdaptationMode::kOff;
  ThrustAdaptation off(cfg, motor, v.mass_kg, v.gravity_m_s2);
  off.update_voltage(14.5);
  off.update_km(f_h, 0.5 * v.gravity_m_s2, 0.01);
  EXPECT_EQ(off.gain(), 1.0);
}

TEST(ThrustAdaptation, KmConvergesToTheTrueGain) {
  const MotorParams motor;
  const VehicleParams v;
  ThrustAdaptation ta(ThrustAdaptationConfig{}, motor, v.mass_kg, v.gravity_m_s2);
  const double f_h = v.mass_kg * v.gravity_m_s2 / kMotorCount;
  const double V = 15.0, K_true = motor.true_gain(V) * 0.95;  // plus an unmodelled 5 %
  ta.update_voltage(V);
  for (int k = 0; k < 1000; ++k) {  // 10 s at 100 Hz of an ideal hover
    // The controller asks for f_h with gain K; the motors give K_true / K of it.
    const double measured_thrust = f_h * K_true / ta.gain();
    ta.update_km(f_h, kMotorCount * measured_thrust / v.mass_kg, 0.01);
  }
  EXPECT_NEAR(ta.gain(), K_true, 1e-3);
  // The clamp holds for an absurd measurement.
  for (int k = 0; k < 1000; ++k) ta.update_km(f_h, 100.0, 0.01);
  EXPECT_DOUBLE_EQ(ta.k_M(), ThrustAdaptationConfig{}.km_max);
}

TEST(Mixer, AllocationInvertsTheWrenchAndSaturatesByPriority) {
  const VehicleParams v;
  const MotorParams p;
  const auto layout = v.motor_layout();
  const Mixer mixer(layout, p.torque_coefficient_m);
  const double c = 24.0;
  const Eigen::Vector3d tau(0.3, -0.2, 0.05);
  const MixerResult r = mixer.allocate(c, tau, 0.0, 14.0);
  EXPECT_EQ(r.roll_pitch_scale, 1.0);
  EXPECT_EQ(r.yaw_scale, 1.0);
  // Independent physics: sum of r_i x f_i e_z plus the rotor drag torques.
  double total = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < kMotorCount; ++i) {
    total += r.thrusts[i];
    torque += layout[i].p_B.cross(Eigen::Vector3d(0, 0, r.thrusts[i]));
    torque.z() += layout[i].yaw_sign * p.torque_coefficient_m * r.thrusts[i];
  }
  EXPECT_NEAR(total, c, 1e-12);
  EXPECT_LT((torque - tau).norm(), 1e-12);
  // A positive roll torque (about +x) comes from the left motors (+y).
  const MixerResult roll = mixer.allocate(c, Eigen::Vector3d(0.5, 0, 0), 0.0, 14.0);
  EXPECT_GT(roll.thrusts[1] + roll.thrusts[2], roll.thrusts[0] + roll.thrusts[3]);
  // Saturated: collective kept, roll/pitch scaled, yaw dropped first.
  const MixerResult sat = mixer.allocate(50.0, Eigen::Vector3d(2.0, 0.0, 0.5), 0.0, 14.0);
  double s = 0.0;
  for (double f : sat.thrusts) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 14.0);
    s += f;
  }
  EXPECT_NEAR(s, 50.0, 1e-9);
  EXPECT_LT(sat.roll_pitch_scale, 1.0);
  EXPECT_EQ(sat.yaw_scale, 0.0);
  EXPECT_NEAR(mixer.wrench(sat.thrusts)[1], 2.0 * sat.roll_pitch_scale, 1e-9);
}

TEST(YawPolicy, GoalFixedAndHold) {
  YawPolicyConfig cfg;
  YawPolicy goal(cfg, Eigen::Vector3d(30.0, 0.0, 1.0));
  EXPECT_NEAR(goal.desired_yaw(Eigen::Vector3d(0, 0, 1)), 0.0, 1e-15);
  EXPECT_NEAR(goal.desired_yaw(Eigen::Vector3d(30, -5, 1)), M_PI / 2, 1e-15);
  EXPECT_NEAR(goal.desired_yaw(Eigen::Vector3d(35, 5, 1)), -3 * M_PI / 4, 1e-15);
  // Within the hold distance the last yaw is kept, not the ill-defined bearing.
  EXPECT_NEAR(goal.desired_yaw(Eigen::Vector3d(30.1, 0.2, 1)), -3 * M_PI / 4, 1e-15);
  cfg.mode = YawMode::kFixed;
  cfg.fixed_yaw_rad = 0.3;
  YawPolicy fixed(cfg, Eigen::Vector3d(30.0, 0.0, 1.0));
  EXPECT_EQ(fixed.desired_yaw(Eigen::Vector3d(0, 10, 1)), 0.3);
}

TEST(VehicleParams, FlatPlateDrag) {
  const VehicleParams v;
  const Eigen::Vector3d f = v.drag_force_B(Eigen::Vector3d(3.0, 0.0, -1.0));
  EXPECT_NEAR(f.x(), -0.5 * 1.225 * 1.1 * 0.025 * 9.0, 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-15);
  EXPECT_NEAR(f.z(), 0.5 * 1.225 * 1.1 * 0.05 * 1.0, 1e-12);
}

}  // namespace
}  // namespace rappids
