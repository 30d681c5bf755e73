// Input feasibility against dense sampling of the exact thrust and body rate
// over many random primitives, plus analytic cases and invariants.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "planners/input_feasibility.hpp"
#include "planners/trajectory.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

const Eigen::Vector3d kGravityW(0.0, 0.0, -9.81);

Eigen::Vector3d uniform_vec(Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

/// The test distribution of the brief: p0 = 0, v0 in +-3 m/s, a0 in +-10
/// m/s^2, pT in +-4 m per axis, T in [0.3, 4] s.
Trajectory random_trajectory(Rng& rng) {
  const Eigen::Vector3d v0 = uniform_vec(rng, -3, 3);
  const Eigen::Vector3d a0 = uniform_vec(rng, -10, 10);
  const Eigen::Vector3d pT = uniform_vec(rng, -4, 4);
  const double T = rng.uniform(0.3, 4.0);
  return Trajectory(Eigen::Vector3d::Zero(), v0, a0, pT, T);
}

/// Extremes of the exact inputs on a grid of N = 2^k >= T / 1 ms points
/// (so every dyadic split time of the checker lies on the grid).
struct Sampled {
  double f_min = INFINITY;       // min |s'' - g|
  double f_max = 0.0;            // max |s'' - g|
  double w_max = 0.0;            // max |n x s'''| / |s'' - g| (exact body rate)
  double w_bound_max = 0.0;      // max |s'''| / |s'' - g| (the bound the check uses)
  double tilt_max = 0.0;         // max angle of s'' - g from the vertical -g/|g| [rad]
};

Sampled sample(const Trajectory& tr, const Eigen::Vector3d& g) {
  const double T = tr.duration();
  int N = 1;
  while (T / N > 1e-3) N *= 2;
  double f[3][4], j[3][3];
  for (int i = 0; i < 3; ++i) {
    const auto& c = tr.coeffs(i);
    f[i][0] = 2 * c[2] - g[i];
    f[i][1] = 6 * c[3];
    f[i][2] = 12 * c[4];
    f[i][3] = 20 * c[5];
    j[i][0] = 6 * c[3];
    j[i][1] = 24 * c[4];
    j[i][2] = 60 * c[5];
  }
  Sampled s;
  const Eigen::Vector3d up = -g.normalized();
  for (int k = 0; k <= N; ++k) {
    const double t = T * k / N;
    double fv[3], jv[3];
    for (int i = 0; i < 3; ++i) {
      fv[i] = ((f[i][3] * t + f[i][2]) * t + f[i][1]) * t + f[i][0];
      jv[i] = (j[i][2] * t + j[i][1]) * t + j[i][0];
    }
    const double f2 = fv[0] * fv[0] + fv[1] * fv[1] + fv[2] * fv[2];
    const double j2 = jv[0] * jv[0] + jv[1] * jv[1] + jv[2] * jv[2];
    const double cx = fv[1] * jv[2] - fv[2] * jv[1];
    const double cy = fv[2] * jv[0] - fv[0] * jv[2];
    const double cz = fv[0] * jv[1] - fv[1] * jv[0];
    const double fn = std::sqrt(f2);
    s.f_min = std::min(s.f_min, fn);
    s.f_max = std::max(s.f_max, fn);
    s.w_max = std::max(s.w_max, f2 > 0 ? std::sqrt(cx * cx + cy * cy + cz * cz) / f2 : INFINITY);
    s.w_bound_max = std::max(s.w_bound_max, f2 > 0 ? std::sqrt(j2) / fn : INFINITY);
    const double vertical = up.x() * fv[0] + up.y() * fv[1] + up.z() * fv[2];
    s.tilt_max = std::max(s.tilt_max, fn > 0 ? std::acos(std::clamp(vertical / fn, -1.0, 1.0)) : M_PI);
  }
  return s;
}

/// Dense-sampling cross-check of the proofs under `lim` over `kTrials`
/// random primitives; at most `max_strict` of the truly feasible ones may be
/// rejected, at least `min_feasible` of all must be certified.
void dense_cross_check(const InputLimits& lim, int kTrials, double max_strict, int min_feasible) {
  lim.validate();
  Rng rng(21);
  constexpr double kTol = 1e-9;   // rounding
  constexpr double kGrid = 1e-2;  // thrust extremes between grid points [m/s^2]
  int counts[6] = {0, 0, 0, 0, 0, 0};
  int needless = 0, needless_vs_bound = 0, truly_feasible = 0;
  for (int n = 0; n < kTrials; ++n) {
    const Trajectory tr = random_trajectory(rng);
    const InputFeasibility r = check_input_feasibility(tr, kGravityW, lim);
    const Sampled s = sample(tr, kGravityW);
    ++counts[static_cast<int>(r)];
    const bool violation = s.f_min < lim.f_min - kTol || s.f_max > lim.f_max + kTol ||
                           s.w_max > lim.w_max * (1 + kTol) || s.tilt_max > lim.max_tilt + kTol;
    const bool bound_violation = violation || s.w_bound_max > lim.w_max * (1 + kTol);
    truly_feasible += !violation;
    switch (r) {
      case InputFeasibility::kFeasible:
        ASSERT_FALSE(violation) << "trial " << n << ": f in [" << s.f_min << ", " << s.f_max
                                << "], w " << s.w_max << ", tilt " << s.tilt_max;
        // Stronger: the check bounds |s'''| / f, so that bound holds too.
        ASSERT_LE(s.w_bound_max, lim.w_max * (1 + kTol)) << "trial " << n;
        break;
      case InputFeasibility::kThrustTooHigh:
        ASSERT_GT(s.f_max, lim.f_max - kGrid) << "trial " << n;
        break;
      case InputFeasibility::kThrustTooLow:
        ASSERT_LT(s.f_min, lim.f_min + kGrid) << "trial " << n;
        break;
      case InputFeasibility::kBodyRateTooHigh:
        ASSERT_GT(s.w_max, lim.w_max * (1 - 1e-6)) << "trial " << n;
        break;
      case InputFeasibility::kTiltTooHigh:  // exact at a checked time, which lies on the grid
        ASSERT_GT(s.tilt_max, lim.max_tilt - 1e-6) << "trial " << n;
        break;
      case InputFeasibility::kIndeterminable: break;
    }
    if (r != InputFeasibility::kFeasible) {
      needless += !violation;
      needless_vs_bound += !bound_violation;
    }
  }
  const double strict = static_cast<double>(needless) / truly_feasible;
  std::cout << "[ input feasibility ] " << kTrials << " trajectories: feasible " << counts[0]
            << ", thrust_too_low " << counts[1] << ", thrust_too_high " << counts[2]
            << ", body_rate_too_high " << counts[3] << ", tilt_too_high " << counts[4]
            << ", indeterminable " << counts[5] << "\n"
            << "  dense sampling finds no violation in " << truly_feasible << "; of these "
            << needless << " rejected (" << 100.0 * strict << " %); rejected although even the "
            << "|jerk|/thrust rate bound holds everywhere: " << needless_vs_bound << "\n";
  EXPECT_LT(strict, max_strict);
  EXPECT_GT(counts[0], min_feasible);  // the distribution is not trivially infeasible
  EXPECT_GT(counts[1] + counts[2] + counts[3] + counts[4], kTrials / 10);
  if (lim.max_tilt < M_PI) {
    EXPECT_GT(counts[4], kTrials / 20);  // the tilt proofs are exercised
  }
}

TEST(InputFeasibility, NeverFeasibleWhereDenseSamplingFindsAViolation) {
  InputLimits lim;  // f in [5, 30] m/s^2, w_max 20 rad/s, tilt off
  lim.max_tilt = M_PI;
  dense_cross_check(lim, 100000, 0.20, 10000);
}

TEST(InputFeasibility, NeverFeasibleWhereDenseSamplingFindsAViolationWithTilt) {
  // The defaults, with the 0.5 rad tilt limit: in this wide distribution
  // (a0 up to 10 m/s^2 per axis) 2 in 3 primitives tilt too far; the section
  // bound (least vertical thrust against the largest |s'' - g|) is looser
  // than the thrust bounds: measured 22 % of the truly feasible rejected.
  dense_cross_check(InputLimits{}, 50000, 0.30, 2500);
}

TEST(InputFeasibility, TiltLimitAnalyticCases) {
  // Constant horizontal acceleration a (v0 = at-rest start with a0 = a,
  // pT = a T^2 / 2 + v0 T with the end conditions of the primitive do not
  // keep a constant, so use a straight-line hop and its exact tilt instead):
  // hover is tilt 0; a trajectory whose thrust is tilted 40 deg at t = 0
  // fails a 0.5 rad limit and passes a 0.8 rad one; pi disables the check.
  InputLimits lim;
  lim.f_min = 0.0;
  const Trajectory hover(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                         Eigen::Vector3d::Zero(), 1.0);
  EXPECT_EQ(check_input_feasibility(hover, kGravityW, lim), InputFeasibility::kFeasible);
  const double a = 9.81 * std::tan(40.0 * M_PI / 180.0);  // 40 deg at t = 0
  const Trajectory tilted(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d(a, 0, 0),
                          Eigen::Vector3d(0.5, 0, 0), 2.0);
  const Sampled s = sample(tilted, kGravityW);
  EXPECT_NEAR(s.tilt_max, 40.0 * M_PI / 180.0, 1e-9);  // the largest tilt is at t = 0
  lim.max_tilt = 0.5;
  EXPECT_EQ(check_input_feasibility(tilted, kGravityW, lim), InputFeasibility::kTiltTooHigh);
  lim.max_tilt = 0.8;
  EXPECT_EQ(check_input_feasibility(tilted, kGravityW, lim), InputFeasibility::kFeasible);
  lim.max_tilt = M_PI;
  EXPECT_EQ(check_input_feasibility(tilted, kGravityW, lim), InputFeasibility::kFeasible);
  EXPECT_STREQ(to_string(InputFeasibility::kTiltTooHigh), "tilt_too_high");
}

TEST(InputFeasibility, HoverAndThrustLimits) {
  const Eigen::Vector3d p(1, 2, 3), z = Eigen::Vector3d::Zero();
  const Trajectory hover(p, z, z, p, 2.0);  // thrust = |g| = 9.81, rate 0
  InputLimits lim;
  EXPECT_EQ(check_input_feasibility(hover, kGravityW, lim), InputFeasibility::kFeasible);
  lim.f_min = 10.0;
  EXPECT_EQ(check_input_feasibility(hover, kGravityW, lim), InputFeasibility::kThrustTooLow);
  lim.f_min = 5.0;
  lim.f_max = 9.0;
  EXPECT_EQ(check_input_feasibility(hover, kGravityW, lim), InputFeasibility::kThrustTooHigh);
  // Starting in free fall: zero thrust at t = 0.
  const Trajectory fall(p, z, kGravityW, p, 2.0);
  EXPECT_EQ(check_input_feasibility(fall, kGravityW, InputLimits{}),
            InputFeasibility::kThrustTooLow);
  // Starting at 2.5 g upward acceleration: thrust 34 m/s^2 at t = 0.
  const Trajectory up(p, z, Eigen::Vector3d(0, 0, 25.0), p + Eigen::Vector3d(0, 0, 1), 2.0);
  EXPECT_EQ(check_input_feasibility(up, kGravityW, InputLimits{}),
            InputFeasibility::kThrustTooHigh);
  // A gentle 1 m hop in 3 s is feasible.
  const Trajectory hop(p, z, z, p + Eigen::Vector3d(1, 0, 0), 3.0);
  EXPECT_EQ(check_input_feasibility(hop, kGravityW, InputLimits{}), InputFeasibility::kFeasible);
}

TEST(InputFeasibility, VerticalMotionIsNeverARateViolation) {
  // Jerk parallel to thrust: the exact body rate is 0 even where the
  // |jerk| / thrust bound is large, so kBodyRateTooHigh must never be claimed.
  Rng rng(22);
  int decided = 0;
  for (int n = 0; n < 5000; ++n) {
    const double T = rng.uniform(0.3, 2.0);
    const Trajectory tr(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, rng.uniform(-3, 3)),
                        Eigen::Vector3d(0, 0, rng.uniform(-5, 5)),
                        Eigen::Vector3d(0, 0, rng.uniform(-2, 2)), T);
    const InputFeasibility r = check_input_feasibility(tr, kGravityW, InputLimits{});
    EXPECT_NE(r, InputFeasibility::kBodyRateTooHigh);
    decided += r != InputFeasibility::kIndeterminable;
  }
  EXPECT_GT(decided, 0);
}

TEST(InputFeasibility, ProofsAgreeAcrossFrames) {
  // The thrust and the rate do not depend on the frame; the box bounds do.
  // A frame change may turn feasible into indeterminable, never into a proof
  // of infeasibility (and vice versa).
  Rng rng(23);
  int same = 0;
  for (int n = 0; n < 20000; ++n) {
    const Trajectory tr = random_trajectory(rng);
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal())
            .normalized()
            .toRotationMatrix();
    const Trajectory tc = tr.transformed(R, uniform_vec(rng, -5, 5));
    const auto a = check_input_feasibility(tr, kGravityW, InputLimits{});
    const auto b = check_input_feasibility(tc, R * kGravityW, InputLimits{});
    auto proof = [](InputFeasibility x) {
      return x != InputFeasibility::kFeasible && x != InputFeasibility::kIndeterminable;
    };
    EXPECT_FALSE(a == InputFeasibility::kFeasible && proof(b)) << n;
    EXPECT_FALSE(b == InputFeasibility::kFeasible && proof(a)) << n;
    same += a == b;
    if (HasFailure()) return;
  }
  EXPECT_GT(same, 15000);
}

TEST(InputFeasibility, MinSectionTimeLimitsTheRecursion) {
  // With one allowed section, close calls are left undecided; the default
  // recursion decides at least as many and never contradicts a decision.
  Rng rng(24);
  InputLimits coarse;
  coarse.min_section_time = 100.0;
  int undecided_coarse = 0, undecided_fine = 0;
  for (int n = 0; n < 20000; ++n) {
    const Trajectory tr = random_trajectory(rng);
    const auto fine = check_input_feasibility(tr, kGravityW, InputLimits{});
    const auto c = check_input_feasibility(tr, kGravityW, coarse);
    undecided_coarse += c == InputFeasibility::kIndeterminable;
    undecided_fine += fine == InputFeasibility::kIndeterminable;
    if (c == InputFeasibility::kFeasible) {
      EXPECT_EQ(fine, InputFeasibility::kFeasible);
    }
  }
  EXPECT_GT(undecided_coarse, undecided_fine);
}

TEST(InputFeasibility, WorkCountsTheSectionsOfTheRecursion) {
  const Eigen::Vector3d p(1, 2, 3), z = Eigen::Vector3d::Zero();
  // Hover: proven on the whole trajectory at once, one section.
  const Trajectory hover(p, z, z, p, 2.0);
  InputFeasibilityWork w = check_input_feasibility_work(hover, kGravityW, InputLimits{});
  EXPECT_EQ(w.result, InputFeasibility::kFeasible);
  EXPECT_EQ(w.sections, 1);
  // Free fall at t = 0 is refused at the first checked time, before any section.
  w = check_input_feasibility_work(Trajectory(p, z, kGravityW, p, 2.0), kGravityW, InputLimits{});
  EXPECT_EQ(w.result, InputFeasibility::kThrustTooLow);
  EXPECT_EQ(w.sections, 0);
  // Otherwise the same verdict as check_input_feasibility; every halving adds
  // two sections, so a feasible verdict has an odd count (a binary tree's
  // nodes), and min_section_time bounds the depth: at most 2T/min_section - 1.
  Rng rng(25);
  int halved = 0;
  for (int n = 0; n < 20000; ++n) {
    const Trajectory tr = random_trajectory(rng);
    const InputLimits lim;
    w = check_input_feasibility_work(tr, kGravityW, lim);
    ASSERT_EQ(w.result, check_input_feasibility(tr, kGravityW, lim)) << n;
    ASSERT_GE(w.sections, 0);
    if (w.result == InputFeasibility::kFeasible) {
      EXPECT_EQ(w.sections % 2, 1) << n;
    }
    EXPECT_LE(w.sections, 2.0 * tr.duration() / lim.min_section_time) << n;
    halved += w.sections > 1;
  }
  EXPECT_GT(halved, 1000) << "the random trajectories exercise the recursion";
}

TEST(InputFeasibility, ValidateNamesTheField) {
  auto expect_bad = [](InputLimits l, const char* field) {
    try {
      l.validate();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  InputLimits l;
  EXPECT_NO_THROW(l.validate());
  l.f_min = -1;
  expect_bad(l, "f_min");
  l = {};
  l.f_max = 4;
  expect_bad(l, "f_max");
  l = {};
  l.w_max = 0;
  expect_bad(l, "w_max");
  l = {};
  l.min_section_time = NAN;
  expect_bad(l, "min_section_time");
  l = {};
  l.max_tilt = 0;
  expect_bad(l, "max_tilt");
  EXPECT_STREQ(to_string(InputFeasibility::kBodyRateTooHigh), "body_rate_too_high");
}

}  // namespace
}  // namespace rappids
