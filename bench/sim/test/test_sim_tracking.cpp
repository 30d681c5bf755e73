// Tracking a straight rest-to-rest minimum-jerk reference, 10 m along x in
// 5 s (peak 3.75 m/s, 2.3 m/s^2, 4.8 m/s^3; the test computes it), with the
// default noise, drag and kv+km adaptation.
// Documented bound: max position error 5 cm with the jerk feedforward,
// 12 cm without it (the attitude loop then lags the feedforward acceleration;
// measured ~1.6 cm and ~7 cm); within 3 cm and 5 cm/s of the end point 2 s
// after the end. A large step (3 m and a quarter turn of yaw at once) must
// settle without divergence, within the tilt and rate limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "bench/sim/test/sim_test_support.hpp"

namespace rappids {
namespace {

struct TrackResult {
  double max_error = 0.0;
  double final_error = 0.0;
  double final_speed = 0.0;
  double max_speed = 0.0;
};

TrackResult track(bool jerk_feedforward, const Eigen::Vector3d& dir, double yaw) {
  VehicleConfig cfg;
  const Eigen::Vector3d p0(0.0, 0.0, 1.0), p1 = p0 + 10.0 * dir;
  const double T = 5.0;
  RigidBodyState x0 = sim_test::hover_state(p0);
  x0.q_WB = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  Vehicle v(cfg, 11, x0);
  TrackResult r;
  auto ref = [&](double t) {
    ControlReference c = sim_test::min_jerk(p0, p1, T, t);
    if (!jerk_feedforward) c.j_W.setZero();
    c.yaw = yaw;
    return c;
  };
  sim_test::fly(v, T + 2.0, ref, [&](const Vehicle& veh, double t) {
    // Compare with the reference at the same instant.
    const double e = (veh.truth().p_W - sim_test::min_jerk(p0, p1, T, t).p_W).norm();
    r.max_error = std::max(r.max_error, e);
    r.max_speed = std::max(r.max_speed, veh.truth().v_W.norm());
  });
  r.final_error = (v.truth().p_W - p1).norm();
  r.final_speed = v.truth().v_W.norm();
  return r;
}

TEST(SimTracking, MinJerkAlongX) {
  const TrackResult ff = track(true, Eigen::Vector3d::UnitX(), 0.0);
  const TrackResult noff = track(false, Eigen::Vector3d::UnitX(), 0.0);
  std::printf("min-jerk 10 m / 5 s: max err %.4f m (jerk ff), %.4f m (no jerk ff); final err %.4f m, speed %.4f m/s, max speed %.3f m/s\n",
              ff.max_error, noff.max_error, ff.final_error, ff.final_speed, ff.max_speed);
  EXPECT_GT(ff.max_speed, 3.5);  // it really flew the reference
  EXPECT_LT(ff.max_error, 0.05);
  EXPECT_LT(noff.max_error, 0.12);
  EXPECT_LT(ff.max_error, noff.max_error);  // the feedforward is wired correctly
  EXPECT_LT(ff.final_error, 0.03);
  EXPECT_LT(ff.final_speed, 0.05);
}

TEST(SimTracking, MinJerkDiagonalClimbWithYaw) {
  // A different axis mix and heading: exercises roll, pitch and the yaw frame.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.6, -0.7, 0.2).normalized();
  const TrackResult r = track(true, dir, 1.0);
  std::printf("min-jerk diagonal, yaw 1 rad: max err %.4f m, final err %.4f m\n", r.max_error, r.final_error);
  EXPECT_LT(r.max_error, 0.05);
  EXPECT_LT(r.final_error, 0.03);
}

TEST(SimTracking, LargeStepSettles) {
  VehicleConfig cfg;
  const Eigen::Vector3d p0(0.0, 0.0, 1.0), p1(3.0, -2.0, 2.0);
  Vehicle v(cfg, 5, sim_test::hover_state(p0));
  ControlReference ref;
  ref.p_W = p1;
  ref.yaw = 1.5;
  double max_tilt = 0.0, max_rate = 0.0;
  sim_test::fly(v, 8.0, [&](double) { return ref; }, [&](const Vehicle& veh, double) {
    const Eigen::Vector3d z_B = veh.truth().q_WB * Eigen::Vector3d::UnitZ();
    max_tilt = std::max(max_tilt, std::acos(std::clamp(z_B.z(), -1.0, 1.0)));
    max_rate = std::max(max_rate, veh.truth().w_B.norm());
  });
  const double yaw = std::atan2((v.truth().q_WB * Eigen::Vector3d::UnitX()).y(), (v.truth().q_WB * Eigen::Vector3d::UnitX()).x());
  std::printf("step: final err %.4f m, yaw %.4f rad, max tilt %.3f rad, max rate %.3f rad/s\n",
              (v.truth().p_W - p1).norm(), yaw, max_tilt, max_rate);
  EXPECT_LT((v.truth().p_W - p1).norm(), 0.03);
  EXPECT_NEAR(yaw, 1.5, 0.02);
  EXPECT_LT(max_tilt, cfg.controller.max_tilt_rad + 0.1);
  EXPECT_LT(max_rate, cfg.controller.max_rate_rad_s + 1.0);
}

}  // namespace
}  // namespace rappids
