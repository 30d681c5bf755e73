// Determinism: the same seed gives bit-identical trajectories (truth,
// estimate, IMU, battery, adaptation) on repeat, also when the physics is
// stepped in different chunks of the same substep size; a different seed
// gives a different trajectory (the seed is really used).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "bench/sim/test/sim_test_support.hpp"

namespace rappids {
namespace {

std::vector<double> record(std::uint64_t seed, int physics_chunks) {
  VehicleConfig cfg;
  const Eigen::Vector3d p0(0.0, 0.0, 1.0), p1(6.0, 1.0, 1.5);
  Vehicle v(cfg, seed, sim_test::hover_state(p0));
  std::vector<double> out;
  const double dt = cfg.control_dt_s;
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt;
    ControlReference r = sim_test::min_jerk(p0, p1, 2.5, t);
    r.yaw = 0.2;
    v.step_control(r, t);
    for (int c = 0; c < physics_chunks; ++c) v.step_physics(dt / physics_chunks);
    const RigidBodyState& x = v.truth();
    const RigidBodyState& e = v.estimate();
    for (const Eigen::Vector3d* vec : {&x.p_W, &x.v_W, &x.w_B, &e.p_W, &e.v_W,
                                       &v.imu().specific_force_B, &v.imu().angular_velocity_B})
      out.insert(out.end(), vec->data(), vec->data() + 3);
    out.insert(out.end(), x.q_WB.coeffs().data(), x.q_WB.coeffs().data() + 4);
    out.push_back(v.battery_voltage());
    out.push_back(v.k_V());
    out.push_back(v.k_M());
    out.push_back(v.collective_thrust_command());
    const Eigen::Vector3d a0 = v.planner_a0();
    out.insert(out.end(), a0.data(), a0.data() + 3);
  }
  return out;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SimDeterminism, SameSeedSameBits) {
  const auto a = record(42, 1), b = record(42, 1);
  EXPECT_TRUE(bit_identical(a, b));
  // 10 ms as one call (10 substeps of 1 ms) or as ten 1 ms calls: the same substeps.
  const auto c = record(42, 10);
  EXPECT_TRUE(bit_identical(a, c));
}

TEST(SimDeterminism, DifferentSeedDifferentTrajectory) {
  const auto a = record(42, 1), b = record(43, 1);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_FALSE(bit_identical(a, b));
}

}  // namespace
}  // namespace rappids
