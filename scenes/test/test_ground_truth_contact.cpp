// GroundTruth::first_contact (swept sphere) against dense sampling of the
// clearance along the path in 1 mm steps, and an analytic case.
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/forest_generator.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

// A smooth trajectory-like path: constant velocity plus a sinusoidal weave,
// p(t) = p0 + v t + A sin(w t + phi) (per axis); |p'| <= |v| + |A w|.
struct WeavePath {
  Eigen::Vector3d p0, v, amp, w, phase;
  Eigen::Vector3d operator()(double t) const {
    return p0 + v * t + amp.cwiseProduct((w * t + phase).array().sin().matrix());
  }
  double max_speed() const { return v.norm() + amp.cwiseProduct(w).norm(); }
};

WeavePath random_path(Rng& rng, const ForestSpec& spec) {
  WeavePath p;
  p.p0 = Eigen::Vector3d(rng.uniform(2.0, 10.0), rng.uniform(-6.0, 6.0), rng.uniform(0.8, 2.0));
  p.v = Eigen::Vector3d(rng.uniform(1.0, 5.0), rng.uniform(-1.0, 1.0), rng.uniform(-0.2, 0.2));
  p.amp = Eigen::Vector3d(rng.uniform(0.0, 0.5), rng.uniform(0.0, 1.5), rng.uniform(0.0, 0.5));
  p.w = Eigen::Vector3d(rng.uniform(0.5, 3.0), rng.uniform(0.5, 3.0), rng.uniform(0.5, 3.0));
  p.phase = Eigen::Vector3d(rng.uniform(0.0, 6.28), rng.uniform(0.0, 6.28), rng.uniform(0.0, 6.28));
  (void)spec;
  return p;
}

void check_paths(const ForestSpec& spec, std::uint64_t seed, int n_paths) {
  const GroundTruth gt(generate_forest(spec, seed).geometry);
  Rng rng(seed + 100);
  int contacts = 0, free_paths = 0;
  for (int n = 0; n < n_paths; ++n) {
    const WeavePath path = random_path(rng, spec);
    const double radius = rng.uniform(0.0, 0.6), t1 = 3.0;
    const double vmax = path.max_speed();
    const std::optional<double> hit = gt.first_contact(path, 0.0, t1, vmax, radius);
    // Dense sampling: the path moves at most 1 mm between samples.
    const double dt = 1e-3 / vmax;
    std::optional<double> dense_hit;
    for (double t = 0.0; t <= t1; t += dt) {
      const double c = gt.clearance(path(t));
      if (hit && t < *hit) {
        ASSERT_GE(c, radius - 1e-12) << "contact before the reported time, path " << n;
      }
      if (!hit) {
        ASSERT_GE(c, radius - 1e-12) << "contact missed, path " << n << " t " << t;
      }
      if (!dense_hit && c <= radius) dense_hit = t;
    }
    if (hit) {
      ++contacts;
      EXPECT_GE(*hit, 0.0);
      EXPECT_LE(*hit, t1);
      EXPECT_LT(gt.clearance(path(*hit)), radius + 1e-3) << "path " << n;
      if (*hit > 0.0) {
        EXPECT_GE(gt.clearance(path(*hit)), radius - 1e-12);
      }
      // Dense sampling finds contact no earlier than sphere tracing (up to one sample).
      if (dense_hit) {
        EXPECT_LE(*hit, *dense_hit + dt);
      }
    } else {
      ++free_paths;
      EXPECT_FALSE(dense_hit.has_value());
    }
  }
  EXPECT_GT(contacts, n_paths / 5);
  EXPECT_GT(free_paths, 0);
}

TEST(FirstContact, MatchesDenseSamplingFlat) {
  ForestSpec spec;
  spec.density = 0.1;
  check_paths(spec, 3, 40);
}

TEST(FirstContact, MatchesDenseSamplingRoughWithBushes) {
  ForestSpec spec;
  spec.density = 0.05;
  spec.rough_ground = true;
  spec.ground_roughness = 0.3;
  spec.bush_density = 0.03;
  check_paths(spec, 4, 30);
}

// A vertical cylinder of radius 0.5 at x = 5 and a sphere of radius 0.3
// flying along y = 0, z = 1: contact at x = 5 - 0.8.
TEST(FirstContact, AnalyticSegment) {
  Forest f;
  f.mission.area_max = Eigen::Vector2d(10, 10);
  f.geometry.cones.push_back(Cone{{5, 0, -0.5}, {5, 0, 10}, 0.5, 0.5});
  const GroundTruth gt(f.geometry);
  const auto s = gt.first_contact_segment({0, 0, 1}, {10, 0, 1}, 0.3);
  ASSERT_TRUE(s.has_value());
  EXPECT_LE(*s, 0.42 + 1e-12);
  EXPECT_GE(*s, (5.0 - 0.801) / 10.0);
  // Passing beside it at 0.85 m from the axis: no contact for radius 0.3.
  EXPECT_FALSE(gt.first_contact_segment({0, 0.85, 1}, {10, 0.85, 1}, 0.3).has_value());
  // Starting in contact: t0. The ground is z = 0 here.
  EXPECT_EQ(gt.first_contact_segment({0, 0, 0.2}, {10, 0, 0.2}, 0.3), std::optional<double>(0.0));
  // Same along a timed path over [2, 4] s at 5 m/s.
  const auto path = [](double t) { return Eigen::Vector3d(5.0 * (t - 2.0), 0.0, 1.0); };
  const auto t = gt.first_contact(path, 2.0, 4.0, 5.0, 0.3);
  ASSERT_TRUE(t.has_value());
  EXPECT_LE(*t, 2.0 + 4.2 / 5.0 + 1e-12);
  EXPECT_GE(*t, 2.0 + 4.199 / 5.0);
  // A zero-length segment is a point query.
  EXPECT_FALSE(gt.first_contact_segment({1, 1, 1}, {1, 1, 1}, 0.3).has_value());
}

TEST(FirstContact, RejectsBadArguments) {
  const GroundTruth gt(SceneGeometry{});
  const auto path = [](double t) { return Eigen::Vector3d(t, 0, 1); };
  EXPECT_THROW(gt.first_contact(path, 1.0, 0.0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(gt.first_contact(path, 0.0, 1.0, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(gt.first_contact(path, 0.0, 1.0, 1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(gt.first_contact(path, 0.0, std::nan(""), 1.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace rappids
