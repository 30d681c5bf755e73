// The quintic motion primitive: boundary conditions, closed-form jerk cost
// against numerical integration, the minimum-jerk property, frame changes
// and time shifts against direct evaluation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "planners/trajectory.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

Eigen::Vector3d uniform_vec(Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

struct Case {
  Eigen::Vector3d p0, v0, a0, pT;
  double T;
};

Case random_case(Rng& rng) {
  return {uniform_vec(rng, -5, 5), uniform_vec(rng, -4, 4), uniform_vec(rng, -10, 10),
          uniform_vec(rng, -8, 8), rng.uniform(0.2, 5.0)};
}

Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

/// Composite Simpson over [0, T] with n (even) intervals.
double simpson(const std::function<double(double)>& f, double T, int n) {
  const double h = T / n;
  double s = f(0.0) + f(T);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return s * h / 3.0;
}

void expect_vec_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol,
                     const char* what) {
  EXPECT_LE((a - b).norm(), tol * std::max(1.0, b.norm())) << what << ": " << a.transpose()
                                                           << " vs " << b.transpose();
}

TEST(Trajectory, BoundaryConditions) {
  Rng rng(11);
  for (int i = 0; i < 20000; ++i) {
    const Case c = random_case(rng);
    const Trajectory tr(c.p0, c.v0, c.a0, c.pT, c.T);
    EXPECT_EQ(tr.duration(), c.T);
    expect_vec_near(tr.position(0.0), c.p0, 1e-12, "p(0)");
    expect_vec_near(tr.velocity(0.0), c.v0, 1e-12, "v(0)");
    expect_vec_near(tr.acceleration(0.0), c.a0, 1e-12, "a(0)");
    expect_vec_near(tr.position(c.T), c.pT, 1e-9, "p(T)");
    expect_vec_near(tr.velocity(c.T), Eigen::Vector3d::Zero(), 1e-9, "v(T)");
    expect_vec_near(tr.acceleration(c.T), Eigen::Vector3d::Zero(), 1e-9, "a(T)");
    if (HasFailure()) return;
  }
}

TEST(Trajectory, DerivativesMatchFiniteDifferencesAndCoefficients) {
  Rng rng(12);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng);
    const Trajectory tr(c.p0, c.v0, c.a0, c.pT, c.T);
    const double t = rng.uniform(0.1, 0.9) * c.T;
    const double h = 1e-4 * c.T;
    auto fd = [&](auto f) { return Eigen::Vector3d((f(t + h) - f(t - h)) / (2 * h)); };
    const auto P = [&](double s) { return tr.position(s); };
    const auto V = [&](double s) { return tr.velocity(s); };
    const auto A = [&](double s) { return tr.acceleration(s); };
    const double scale = 1.0 / std::pow(std::min(1.0, c.T), 4);
    EXPECT_LE((fd(P) - tr.velocity(t)).norm(), 1e-5 * (1 + tr.velocity(t).norm()) * scale);
    EXPECT_LE((fd(V) - tr.acceleration(t)).norm(), 1e-5 * (1 + tr.acceleration(t).norm()) * scale);
    EXPECT_LE((fd(A) - tr.jerk(t)).norm(), 1e-5 * (1 + tr.jerk(t).norm()) * scale);
    // coeffs(): position from the published power basis.
    for (int ax = 0; ax < 3; ++ax) {
      const auto& k = tr.coeffs(ax);
      double s = 0, tp = 1;
      for (int j = 0; j < 6; ++j, tp *= t) s += k[j] * tp;
      EXPECT_NEAR(s, tr.position(t)[ax], 1e-9 * (1 + std::fabs(s)));
    }
    if (HasFailure()) return;
  }
}

TEST(Trajectory, ClassicRestToRest) {
  // 0 -> 1 in 1 s from rest: s = 10 t^3 - 15 t^4 + 6 t^5, cost 720.
  const Trajectory tr(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                      Eigen::Vector3d(1, 0, 0), 1.0);
  const auto& k = tr.coeffs(0);
  EXPECT_NEAR(k[0], 0, 1e-15);
  EXPECT_NEAR(k[1], 0, 1e-15);
  EXPECT_NEAR(k[2], 0, 1e-15);
  EXPECT_NEAR(k[3], 10, 1e-12);
  EXPECT_NEAR(k[4], -15, 1e-12);
  EXPECT_NEAR(k[5], 6, 1e-12);
  EXPECT_NEAR(tr.jerk_cost(), 720.0, 1e-9);
  // Scaling: distance D in time T costs 720 D^2 / T^5.
  const Trajectory tr2(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                       Eigen::Vector3d(0, 3, 4), 2.0);
  EXPECT_NEAR(tr2.jerk_cost(), 720.0 * 25.0 / 32.0, 1e-9);
}

TEST(Trajectory, JerkCostMatchesSimpson) {
  Rng rng(13);
  for (int i = 0; i < 500; ++i) {
    const Case c = random_case(rng);
    const Trajectory tr(c.p0, c.v0, c.a0, c.pT, c.T);
    const double num = simpson([&](double t) { return tr.jerk(t).squaredNorm(); }, c.T, 2000);
    EXPECT_NEAR(tr.jerk_cost(), num, 1e-9 * num);
    if (HasFailure()) return;
  }
}

TEST(Trajectory, IsMinimumJerkForItsBoundaryConditions) {
  // Adding eps * t^3 (T - t)^3 keeps p, v, a at both ends; the cost must grow.
  Rng rng(14);
  for (int i = 0; i < 300; ++i) {
    const Case c = random_case(rng);
    const Trajectory tr(c.p0, c.v0, c.a0, c.pT, c.T);
    const Eigen::Vector3d dir = uniform_vec(rng, -1, 1);
    const double T = c.T;
    const double eps = rng.uniform(-1, 1) * 10.0 / std::pow(T, 6);
    // third derivative of t^3 (T - t)^3 = T^3 t^3 - 3 T^2 t^4 + 3 T t^5 - t^6
    auto pert_jerk = [&](double t) {
      return 6 * T * T * T - 72 * T * T * t + 180 * T * t * t - 120 * t * t * t;
    };
    const double perturbed = simpson(
        [&](double t) { return (tr.jerk(t) + eps * pert_jerk(t) * dir).squaredNorm(); }, T, 2000);
    EXPECT_GT(perturbed, tr.jerk_cost() * (1 + 1e-12));
    if (HasFailure()) return;
  }
}

TEST(Trajectory, TransformedAgreesWithDirectEvaluation) {
  Rng rng(15);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng);
    const Trajectory tr(c.p0, c.v0, c.a0, c.pT, c.T);
    const Eigen::Matrix3d R = random_rotation(rng);
    const Eigen::Vector3d t = uniform_vec(rng, -20, 20);
    const Trajectory tt = tr.transformed(R, t);
    EXPECT_EQ(tt.duration(), c.T);
    for (int k = 0; k <= 10; ++k) {
      const double s = c.T * k / 10.0;
      expect_vec_near(tt.position(s), R * tr.position(s) + t, 1e-10, "p'");
      expect_vec_near(tt.velocity(s), R * tr.velocity(s), 1e-10, "v'");
      expect_vec_near(tt.acceleration(s), R * tr.acceleration(s), 1e-10, "a'");
      expect_vec_near(tt.jerk(s), R * tr.jerk(s), 1e-10, "j'");
    }
    EXPECT_NEAR(tt.jerk_cost(), tr.jerk_cost(), 1e-10 * tr.jerk_cost());
    // Same primitive as building it from transformed boundary conditions.
    const Trajectory direct(R * c.p0 + t, R * c.v0, R * c.a0, R * c.pT + t, c.T);
    for (int ax = 0; ax < 3; ++ax)
      for (int j = 0; j < 6; ++j)
        EXPECT_NEAR(tt.coeffs(ax)[j], direct.coeffs(ax)[j],
                    1e-9 * (1 + std::fabs(direct.coeffs(ax)[j])));
    if (HasFailure()) return;
  }
}

TEST(Trajectory, TailFromAgreesWithDirectEvaluation) {
  Rng rng(16);
  for (int i = 0; i < 2000; ++i) {
    const Case c = random_case(rng);
    const Trajectory tr(c.p0, c.v0, c.a0, c.pT, c.T);
    const double t0 = rng.uniform() * c.T;
    const Trajectory tail = tr.tail_from(t0);
    EXPECT_NEAR(tail.duration(), c.T - t0, 1e-15 * c.T);
    for (int k = 0; k <= 10; ++k) {
      const double s = tail.duration() * k / 10.0;
      expect_vec_near(tail.position(s), tr.position(t0 + s), 1e-10, "p");
      expect_vec_near(tail.velocity(s), tr.velocity(t0 + s), 1e-10, "v");
      expect_vec_near(tail.acceleration(s), tr.acceleration(t0 + s), 1e-10, "a");
      expect_vec_near(tail.jerk(s), tr.jerk(t0 + s), 1e-10, "j");
    }
    // The tail is itself the primitive from its start state to the same end point.
    const Trajectory rebuilt(tr.position(t0), tr.velocity(t0), tr.acceleration(t0), c.pT,
                             c.T - t0);
    const double tm = 0.5 * (c.T - t0);
    expect_vec_near(tail.position(tm), rebuilt.position(tm), 1e-8, "rebuilt");
    if (HasFailure()) return;
  }
  const Trajectory tr(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                      Eigen::Vector3d(1, 0, 0), 1.0);
  EXPECT_THROW(tr.tail_from(-0.1), std::invalid_argument);
  EXPECT_THROW(tr.tail_from(1.0), std::invalid_argument);
  EXPECT_THROW(tr.tail_from(NAN), std::invalid_argument);
  EXPECT_EQ(tr.tail_from(0.0).coeffs(0), tr.coeffs(0));
}

TEST(Trajectory, BadDurationThrows) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const Eigen::Vector3d e(1, 2, 3);
  EXPECT_THROW(Trajectory(z, z, z, e, 0.0), std::invalid_argument);
  EXPECT_THROW(Trajectory(z, z, z, e, -1.0), std::invalid_argument);
  EXPECT_THROW(Trajectory(z, z, z, e, NAN), std::invalid_argument);
  EXPECT_THROW(Trajectory(z, z, z, e, INFINITY), std::invalid_argument);
  EXPECT_NO_THROW(Trajectory(z, z, z, e, 1e-3));
}

TEST(Trajectory, EvaluationClampsTimeToTheDuration) {
  const Trajectory tr(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 2, 0),
                      Eigen::Vector3d(4, 5, 6), 2.0);
  EXPECT_EQ(tr.position(5.0), tr.position(2.0));
  EXPECT_EQ(tr.velocity(5.0), tr.velocity(2.0));
  EXPECT_EQ(tr.acceleration(5.0), tr.acceleration(2.0));
  EXPECT_EQ(tr.jerk(5.0), tr.jerk(2.0));
  EXPECT_EQ(tr.position(-1.0), tr.position(0.0));
  EXPECT_EQ(tr.velocity(-1.0), tr.velocity(0.0));
  EXPECT_EQ(tr.jerk(-1.0), tr.jerk(0.0));
  EXPECT_NE(tr.position(1.0), tr.position(2.0));
}

}  // namespace
}  // namespace rappids
