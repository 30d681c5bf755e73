// The planner's initial acceleration a0 (the paper, Sec. III-D): the
// thrust-command estimate c z_B / m + g equals the true acceleration in
// steady hover and during a constant-acceleration phase, within 0.05 m/s^2
// on average and 0.4 m/s^2 per sample (~4 sigma: estimator noise jitters c
// and the attitude, rms ~0.1 m/s^2, while the motor lag filters the true
// thrust); and it is much less noisy than the raw IMU estimate R_WB c_B + g
// (vibration, noise, bias).
// Drag is off here: it is a force the thrust-command formula deliberately
// ignores (0.06 m/s^2 at 3 m/s with the defaults). The IMU bias is zero
// because k_M inherits it (a z bias b makes the thrust-command estimate off
// by ~b); the IMU still has noise and vibration.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bench/sim/acceleration_source.hpp"
#include "bench/sim/test/sim_test_support.hpp"

namespace rappids {
namespace {

struct Errors {
  double mean_thrust = 0.0;   // |mean of (a_thrust - a_true)|
  double max_thrust = 0.0;
  double rms_thrust = 0.0;
  double rms_imu = 0.0;
  Eigen::Vector3d mean_true = Eigen::Vector3d::Zero();
  int n = 0;
};

TEST(AccelerationSource, FormulasOnAnalyticCases) {
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  // A body tilted by 0.4 rad about y with thrust m g / cos(0.4) accelerates along +x at g tan(0.4).
  const double m = 2.4, c = m * 9.81 / std::cos(0.4);
  const Eigen::Vector3d a = acceleration_from_thrust_command(c, q, m, g);
  EXPECT_NEAR(a.x(), 9.81 * std::tan(0.4), 1e-12);
  EXPECT_NEAR(a.y(), 0.0, 1e-12);
  EXPECT_NEAR(a.z(), 0.0, 1e-12);
  // The accelerometer of that body reads c / m along z_B.
  const Eigen::Vector3d a_imu = acceleration_from_imu(Eigen::Vector3d(0.0, 0.0, c / m), q, g);
  EXPECT_LT((a_imu - a).norm(), 1e-12);
  AccelerationInputs in;
  in.imu_specific_force_B = {0.0, 0.0, c / m};
  in.q_WB_estimate = q;
  in.collective_thrust_N = c;
  in.mass_kg = m;
  in.true_acceleration_W = {1.0, 2.0, 3.0};
  EXPECT_LT((estimate_acceleration(AccelerationSource::kThrustCommand, in) - a).norm(), 1e-12);
  EXPECT_LT((estimate_acceleration(AccelerationSource::kImu, in) - a).norm(), 1e-12);
  EXPECT_EQ(estimate_acceleration(AccelerationSource::kTruth, in), in.true_acceleration_W);
}

TEST(AccelerationSource, ThrustCommandMatchesTruthInHoverAndConstantAcceleration) {
  VehicleConfig cfg;
  cfg.vehicle.drag_coefficient = 0.0;
  cfg.imu.accel_bias_sigma = 0.0;
  const Eigen::Vector3d p0(0.0, 0.0, 1.0), acc(1.0, 0.5, 0.0);
  const double t_accel = 4.0;  // hover until then, then constant acceleration for 3 s
  Vehicle v(cfg, 21, sim_test::hover_state(p0));
  auto ref = [&](double t) {
    ControlReference r;
    const double s = std::max(0.0, t - t_accel);
    r.p_W = p0 + 0.5 * acc * s * s;
    r.v_W = acc * s;
    r.a_W = t >= t_accel ? acc : Eigen::Vector3d::Zero();
    return r;
  };
  Errors hover, accel;
  auto record = [](Errors& e, const Vehicle& veh, Eigen::Vector3d& sum) {
    const Eigen::Vector3d a_true = veh.true_acceleration_W();
    const Eigen::Vector3d d_thrust = veh.acceleration(AccelerationSource::kThrustCommand) - a_true;
    const Eigen::Vector3d d_imu = veh.acceleration(AccelerationSource::kImu) - a_true;
    sum += d_thrust;
    e.mean_true += a_true;
    e.max_thrust = std::max(e.max_thrust, d_thrust.norm());
    e.rms_thrust += d_thrust.squaredNorm();
    e.rms_imu += d_imu.squaredNorm();
    ++e.n;
  };
  Eigen::Vector3d sum_h = Eigen::Vector3d::Zero(), sum_a = Eigen::Vector3d::Zero();
  const double dt = cfg.control_dt_s;
  for (int k = 0; k < 700; ++k) {
    const double t = k * dt;
    v.step_control(ref(t), t);
    // a0 is what the planner would read now: right after the control update.
    if (t >= 2.0 && t < t_accel) record(hover, v, sum_h);
    if (t >= t_accel + 1.5) record(accel, v, sum_a);
    v.step_physics(dt);
  }
  for (Errors* e : {&hover, &accel}) {
    e->mean_true /= e->n;
    e->rms_thrust = std::sqrt(e->rms_thrust / e->n);
    e->rms_imu = std::sqrt(e->rms_imu / e->n);
  }
  hover.mean_thrust = (sum_h / hover.n).norm();
  accel.mean_thrust = (sum_a / accel.n).norm();
  std::printf("hover: thrust-command mean err %.4f, max %.4f, rms %.4f; imu rms %.4f m/s^2\n", hover.mean_thrust,
              hover.max_thrust, hover.rms_thrust, hover.rms_imu);
  std::printf("accel: true a = (%.3f %.3f %.3f); thrust-command mean err %.4f, max %.4f, rms %.4f; imu rms %.4f\n",
              accel.mean_true.x(), accel.mean_true.y(), accel.mean_true.z(), accel.mean_thrust, accel.max_thrust,
              accel.rms_thrust, accel.rms_imu);
  EXPECT_LT(hover.mean_true.norm(), 0.02);         // it really hovered
  EXPECT_LT((accel.mean_true - acc).norm(), 0.05);  // it really accelerated
  for (const Errors* e : {&hover, &accel}) {
    EXPECT_LT(e->mean_thrust, 0.05);
    EXPECT_LT(e->max_thrust, 0.4);
    EXPECT_GT(e->rms_imu, 3.0 * e->rms_thrust);  // why the paper uses the command
  }
}

}  // namespace
}  // namespace rappids
