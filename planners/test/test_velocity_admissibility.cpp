// Velocity admissibility against dense sampling over many random primitives.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "planners/trajectory.hpp"
#include "planners/velocity_admissibility.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

Eigen::Vector3d uniform_vec(Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

/// p0 = 0, v0 in +-3 m/s, a0 in +-10 m/s^2, pT in +-4 m per axis, T in [0.3, 4] s.
Trajectory random_trajectory(Rng& rng) {
  const Eigen::Vector3d v0 = uniform_vec(rng, -3, 3);
  const Eigen::Vector3d a0 = uniform_vec(rng, -10, 10);
  const Eigen::Vector3d pT = uniform_vec(rng, -4, 4);
  return Trajectory(Eigen::Vector3d::Zero(), v0, a0, pT, rng.uniform(0.3, 4.0));
}

/// Per-axis max |v| on a grid with steps <= 1 ms (including both ends).
Eigen::Vector3d sampled_max_abs_velocity(const Trajectory& tr) {
  const double T = tr.duration();
  const int N = static_cast<int>(std::ceil(T / 1e-3));
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const auto& c = tr.coeffs(i);
    const double k4 = 5 * c[5], k3 = 4 * c[4], k2 = 3 * c[3], k1 = 2 * c[2], k0 = c[1];
    double mi = 0.0;
    for (int k = 0; k <= N; ++k) {
      const double t = T * k / N;
      mi = std::max(mi, std::fabs((((k4 * t + k3) * t + k2) * t + k1) * t + k0));
    }
    m[i] = mi;
  }
  return m;
}

TEST(VelocityAdmissibility, NeverAdmissibleWhereDenseSamplingFindsAViolation) {
  const VelocityLimit lim;  // v_max = 3 m/s per axis
  lim.validate();
  Rng rng(31);
  constexpr int kTrials = 100000;
  int admissible = 0, truly_admissible = 0, needless = 0;
  double worst_excess = 0.0;
  for (int n = 0; n < kTrials; ++n) {
    const Trajectory tr = random_trajectory(rng);
    const bool ok = velocity_admissible(tr, lim);
    const Eigen::Vector3d sampled = sampled_max_abs_velocity(tr);
    const Eigen::Vector3d exact = max_abs_axis_velocity(tr);
    const bool violation = sampled.maxCoeff() > lim.v_max + 1e-9;
    admissible += ok;
    truly_admissible += !violation;
    if (ok) {
      ASSERT_FALSE(violation) << "trial " << n << ": sampled " << sampled.transpose();
    } else {
      needless += !violation;
    }
    // The analytic maximum is an upper bound of the samples and is missed by
    // the grid only near a velocity extremum (error O(jerk dt^2)).
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(exact[i], sampled[i] - 1e-9) << "trial " << n << " axis " << i;
      worst_excess = std::max(worst_excess, exact[i] - sampled[i]);
    }
    ASSERT_EQ(ok, exact.maxCoeff() <= lim.v_max) << "trial " << n;
  }
  const double strict = static_cast<double>(needless) / truly_admissible;
  std::cout << "[ velocity ] " << kTrials << " trajectories: admissible " << admissible
            << ", sampling finds no violation in " << truly_admissible << ", needlessly rejected "
            << needless << " (" << 100.0 * strict << " %); max(analytic - sampled) "
            << worst_excess << " m/s\n";
  EXPECT_LT(strict, 0.20);
  EXPECT_LT(worst_excess, 1e-3);
  EXPECT_GT(admissible, kTrials / 20);
  EXPECT_LT(admissible, kTrials - kTrials / 20);
}

TEST(VelocityAdmissibility, AnalyticRestToRest) {
  // 0 -> D in T from rest: peak speed 15 D / (8 T) at T / 2.
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const Trajectory tr(z, z, z, Eigen::Vector3d(4.0, -2.0, 0.0), 2.0);
  const Eigen::Vector3d m = max_abs_axis_velocity(tr);
  EXPECT_NEAR(m[0], 15.0 * 4.0 / 16.0, 1e-12);
  EXPECT_NEAR(m[1], 15.0 * 2.0 / 16.0, 1e-12);
  EXPECT_NEAR(m[2], 0.0, 1e-15);
  VelocityLimit lim;
  lim.v_max = 3.76;
  EXPECT_TRUE(velocity_admissible(tr, lim));
  lim.v_max = 3.74;
  EXPECT_FALSE(velocity_admissible(tr, lim));
  // Initial velocity beyond the limit is caught at t = 0.
  const Trajectory fast(z, Eigen::Vector3d(0, 0, -3.5), z, Eigen::Vector3d(0, 0, -1), 1.0);
  EXPECT_FALSE(velocity_admissible(fast, VelocityLimit{}));
}

TEST(VelocityAdmissibility, DisabledAcceptsEverything) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const Trajectory crazy(z, Eigen::Vector3d(50, 0, 0), z, Eigen::Vector3d(100, 0, 0), 0.5);
  VelocityLimit lim;
  EXPECT_FALSE(velocity_admissible(crazy, lim));
  lim.enabled = false;
  EXPECT_TRUE(velocity_admissible(crazy, lim));
}

TEST(VelocityAdmissibility, LimitIsPerAxisOfTheFrame) {
  // Diagonal flight at 2.5 m/s per axis (3.54 m/s speed), decelerating to rest:
  // admissible per axis in W, not in a frame rotated 45 degrees about z.
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const Trajectory tr_W(z, Eigen::Vector3d(2.5, 2.5, 0), z, Eigen::Vector3d(2.0, 2.0, 0), 2.0);
  const Eigen::Matrix3d R(Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ()));
  const Trajectory tr_R = tr_W.transformed(R, z);
  EXPECT_LT(max_abs_axis_velocity(tr_W).maxCoeff(), 3.0);
  EXPECT_TRUE(velocity_admissible(tr_W, VelocityLimit{}));
  EXPECT_FALSE(velocity_admissible(tr_R, VelocityLimit{}));
  // The speed itself is frame invariant.
  EXPECT_NEAR(tr_W.velocity(0.3).norm(), tr_R.velocity(0.3).norm(), 1e-12);
}

TEST(VelocityAdmissibility, ValidateNamesTheField) {
  VelocityLimit lim;
  EXPECT_NO_THROW(lim.validate());
  for (double bad : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    lim.v_max = bad;
    try {
      lim.validate();
      ADD_FAILURE() << "no throw for " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("v_max"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace rappids
