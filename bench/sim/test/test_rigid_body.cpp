// The rigid body and its RK4 integrator against analytic solutions and
// invariants: free fall (a parabola, exact for RK4), energy, torque-free
// rotation of an asymmetric body (angular momentum and energy conserved),
// a constant torque about a principal axis (analytic spin-up), and the
// vehicle with its motors off and no drag (free fall through all parts).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bench/sim/rigid_body.hpp"
#include "bench/sim/vehicle.hpp"

namespace rappids {
namespace {

MassProperties asymmetric_body() {
  MassProperties m;
  m.mass_kg = 2.4;
  m.inertia_B = VehicleParams{}.inertia_B();
  return m;
}

TEST(RigidBody, DerivedInertiaMatchesHandComputation) {
  // 4 x 0.1 kg at L = 0.382 / (2 sqrt 2) plus a 2.0 kg 0.20 x 0.15 x 0.10 m box.
  const double L2 = 0.382 * 0.382 / 8.0;
  const Eigen::Matrix3d J = VehicleParams{}.inertia_B();
  EXPECT_NEAR(J(0, 0), 0.4 * L2 + 2.0 * (0.15 * 0.15 + 0.10 * 0.10) / 12.0, 1e-15);
  EXPECT_NEAR(J(1, 1), 0.4 * L2 + 2.0 * (0.20 * 0.20 + 0.10 * 0.10) / 12.0, 1e-15);
  EXPECT_NEAR(J(2, 2), 0.8 * L2 + 2.0 * (0.20 * 0.20 + 0.15 * 0.15) / 12.0, 1e-15);
  EXPECT_NEAR(J(0, 0), 0.01271, 1e-5);
  EXPECT_NEAR(J(1, 1), 0.01563, 1e-5);
  EXPECT_NEAR(J(2, 2), 0.02501, 1e-5);
  EXPECT_EQ(J(0, 1), 0.0);
}

TEST(RigidBody, FreeFallIsTheAnalyticParabola) {
  RigidBodyState x0;
  x0.p_W = {1.0, -2.0, 30.0};
  x0.v_W = {3.0, 0.5, 4.0};
  RigidBody body(asymmetric_body(), x0);
  const Eigen::Vector3d g = body.properties().gravity_W;
  const double dt = 1e-3;
  const int steps = 3000;
  const double e0 = 0.5 * 2.4 * x0.v_W.squaredNorm() - 2.4 * g.dot(x0.p_W);
  double max_p_err = 0.0, max_v_err = 0.0, max_e_err = 0.0;
  for (int k = 1; k <= steps; ++k) {
    body.step(dt, [](double, const RigidBodyState&) { return Wrench{}; });
    const double t = k * dt;
    const Eigen::Vector3d p = x0.p_W + x0.v_W * t + 0.5 * g * t * t;
    const Eigen::Vector3d v = x0.v_W + g * t;
    max_p_err = std::max(max_p_err, (body.state().p_W - p).norm());
    max_v_err = std::max(max_v_err, (body.state().v_W - v).norm());
    const double e = body.kinetic_energy() - 2.4 * g.dot(body.state().p_W);
    max_e_err = std::max(max_e_err, std::abs(e - e0) / std::abs(e0));
  }
  EXPECT_LT(max_p_err, 1e-6);
  EXPECT_LT(max_v_err, 1e-6);
  EXPECT_LT(max_e_err, 1e-9);
}

TEST(RigidBody, TorqueFreeAsymmetricSpinConservesMomentumAndEnergy) {
  RigidBodyState x0;
  x0.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  // Mostly about the intermediate axis (y): the unstable one, the hardest case.
  x0.w_B = {0.2, 5.0, 0.3};
  MassProperties props = asymmetric_body();
  props.gravity_W.setZero();
  RigidBody body(props, x0);
  const Eigen::Vector3d L0 = body.angular_momentum_W();
  const double E0 = body.kinetic_energy();
  double max_L = 0.0, max_E = 0.0, min_wy = 1e9;
  for (int k = 0; k < 10000; ++k) {  // 10 s at 1 kHz
    body.step(1e-3, [](double, const RigidBodyState&) { return Wrench{}; });
    max_L = std::max(max_L, (body.angular_momentum_W() - L0).norm() / L0.norm());
    max_E = std::max(max_E, std::abs(body.kinetic_energy() - E0) / E0);
    min_wy = std::min(min_wy, body.state().w_B.y());
  }
  std::printf("torque-free 10 s: max rel. |L - L0| = %.3g, |E - E0| = %.3g\n", max_L, max_E);
  EXPECT_LT(max_L, 1e-9);
  EXPECT_LT(max_E, 1e-9);
  EXPECT_LT(min_wy, 0.0);  // the intermediate-axis flip really happened (not a trivial spin)
  EXPECT_NEAR(body.state().q_WB.norm(), 1.0, 1e-12);
}

TEST(RigidBody, ConstantTorqueAboutPrincipalAxisSpinsUpAnalytically) {
  MassProperties props = asymmetric_body();
  props.gravity_W.setZero();
  RigidBody body(props);
  const double tau = 0.05, Jz = props.inertia_B(2, 2);
  Wrench w;
  w.torque_B = {0.0, 0.0, tau};
  for (int k = 0; k < 2000; ++k) body.step(1e-3, [&](double, const RigidBodyState&) { return w; });
  const double t = 2.0, alpha = tau / Jz;
  EXPECT_NEAR(body.state().w_B.z(), alpha * t, 1e-9);
  const double angle = 0.5 * alpha * t * t;  // yaw angle, wrapped by the quaternion
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(body.state().q_WB.angularDistance(expected), 1e-8);
}

TEST(RigidBody, VehicleWithMotorsOffFallsFreely) {
  VehicleConfig cfg;
  cfg.vehicle.drag_coefficient = 0.0;
  RigidBodyState x0;
  x0.p_W = {0.0, 0.0, 50.0};
  x0.v_W = {1.0, 0.0, 2.0};
  Vehicle v(cfg, 1, x0, MotorStart::kOff);
  v.command_motors({0.0, 0.0, 0.0, 0.0});
  const double c2 = cfg.motor.curve.c2, c0 = cfg.motor.curve.c0, c1 = cfg.motor.curve.c1;
  ASSERT_LE(c0 * c1 * c1 + c2, 0.0);  // f(0) <= 0: stopped motors give no thrust
  v.step_physics(2.5);
  const double t = 2.5;
  const Eigen::Vector3d g = cfg.vehicle.gravity_W();
  EXPECT_LT((v.truth().p_W - (x0.p_W + x0.v_W * t + 0.5 * g * t * t)).norm(), 1e-6);
  EXPECT_LT((v.truth().v_W - (x0.v_W + g * t)).norm(), 1e-6);
  EXPECT_NEAR(v.time(), 2.5, 1e-12);
  EXPECT_LT((v.true_acceleration_W() - g).norm(), 1e-12);
  // A free-falling accelerometer reads (bias, noise and vibration aside) zero.
  EXPECT_LT((v.acceleration(AccelerationSource::kTruth) - g).norm(), 1e-12);
}

}  // namespace
}  // namespace rappids
