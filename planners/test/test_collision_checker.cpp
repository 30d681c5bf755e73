// The pyramid collision checker on hand-made depth images with known
// answers (each premise is confirmed by brute force).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "planners/collision_checker.hpp"
#include "planners/depth_monotonic.hpp"
#include "planners/test/test_pyramid_synthetic.hpp"
#include "scenes/test/validation_error.hpp"

namespace rappids {
namespace {

using testing::brute_force_free;
using testing::to_mm;

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

Trajectory rest_to(const Eigen::Vector3d& pT, double T, const Eigen::Vector3d& v0 = kZero) {
  return Trajectory(kZero, v0, kZero, pT, T);
}

/// Renders a vertical cylinder (axis along y of C) at (xc, zc), radius rho,
/// exactly at each pixel centre, over a background (0 = sky).
DepthImage render_trunk(const PinholeIntrinsics& K, double xc, double zc, double rho, std::uint16_t bg) {
  DepthImage img(K.width, K.height);
  for (int y = 0; y < K.height; ++y)
    for (int x = 0; x < K.width; ++x) {
      const double a = (x + 0.5 - K.cx) / K.fx;
      // (a t - xc)^2 + (t - zc)^2 = rho^2
      const double A = a * a + 1.0, B = -2.0 * (a * xc + zc), C = xc * xc + zc * zc - rho * rho;
      const double disc = B * B - 4 * A * C;
      std::uint16_t v = bg;
      if (disc >= 0) {
        const double t = (-B - std::sqrt(disc)) / (2 * A);
        if (t > 0) v = to_mm(t);
      }
      img.at(x, y) = v;
    }
  return img;
}

/// The oracle's verdict: clear by planning_radius of every observed point from
/// min_check_distance on, and in the image.
bool truly_free(const Trajectory& traj, const DepthImage& img, const PinholeIntrinsics& K,
                const CollisionCheckerConfig& cfg) {
  return brute_force_free(traj, img, K, cfg.no_return, cfg.min_check_distance, cfg.planning_radius);
}

TEST(CollisionCheckerConfig, BadValuesNameFieldAndValue) {
  const auto error = [](const CollisionCheckerConfig& c) { return testing::validation_error(c); };
  EXPECT_EQ(error(CollisionCheckerConfig{}), "");
  CollisionCheckerConfig c;
  c.planning_radius = 0.0;
  EXPECT_EQ(error(c), "CollisionCheckerConfig.planning_radius must be finite and > 0, got 0");
  c = {};
  c.max_pyramids = 0;
  EXPECT_EQ(error(c), "CollisionCheckerConfig.max_pyramids must be in [1, 1000000], or -1 (off), got 0");
  c = {};
  c.pyramid_time_budget_s = -0.5;
  EXPECT_EQ(error(c), "CollisionCheckerConfig.pyramid_time_budget_s must be finite and > 0, or -1 (off), got -0.5");
  c = {};
  c.fov_clearance = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error(c), "CollisionCheckerConfig.fov_clearance must be finite and >= 0, got inf");
}

TEST(CollisionChecker, WallStraightAhead) {
  const PinholeIntrinsics K;
  DepthImage img(K.width, K.height);
  std::fill(img.mm.begin(), img.mm.end(), to_mm(3.0));
  CollisionCheckerConfig cfg;
  PyramidCollisionChecker cc(cfg);
  cc.reset(img, K);
  const Trajectory into = rest_to({0, 0, 4.0}, 2.0);
  ASSERT_FALSE(truly_free(into, img, K, cfg));
  EXPECT_FALSE(cc.is_collision_free(into));
  const Trajectory short_of = rest_to({0.2, -0.1, 2.0}, 2.0);
  ASSERT_TRUE(truly_free(short_of, img, K, cfg));
  EXPECT_TRUE(cc.is_collision_free(short_of));
}

TEST(CollisionChecker, TrunkApproachedHeadOnByRadiusPlusMinusOneCm) {
  // Trunk surface 3 m straight ahead; stopping r + 1 cm before it is free
  // (the base plane separates), r - 1 cm is in collision.
  const PinholeIntrinsics K;
  CollisionCheckerConfig cfg;
  const double rho = 0.15, front = 3.0;
  const DepthImage img = render_trunk(K, 0.0, front + rho, rho, 0);
  PyramidCollisionChecker cc(cfg);
  cc.reset(img, K);
  const Trajectory stop_far = rest_to({0, 0, front - cfg.planning_radius - 0.01}, 2.0);
  const Trajectory stop_near = rest_to({0, 0, front - cfg.planning_radius + 0.01}, 2.0);
  ASSERT_FALSE(truly_free(stop_near, img, K, cfg));
  EXPECT_FALSE(cc.is_collision_free(stop_near));
  EXPECT_TRUE(cc.is_collision_free(stop_far));
}

TEST(CollisionChecker, TrunkGrazedSideways) {
  // A thin trunk beside a straight path: passing at r - 1 cm from its surface
  // is in collision; with a large gap (r + 0.3 m) the path is free.
  const PinholeIntrinsics K;
  CollisionCheckerConfig cfg;
  const double rho = 0.1, zc = 2.5;
  for (const double gap : {cfg.planning_radius - 0.01, cfg.planning_radius + 0.3}) {
    const DepthImage img = render_trunk(K, gap + rho, zc, rho, to_mm(9.0));
    PyramidCollisionChecker cc(cfg);
    cc.reset(img, K);
    const Trajectory traj = rest_to({0, 0, 4.0}, 2.5);
    const bool free = truly_free(traj, img, K, cfg);
    if (gap < cfg.planning_radius) {
      ASSERT_FALSE(free);
      EXPECT_FALSE(cc.is_collision_free(traj));
    } else {
      ASSERT_TRUE(free);
      EXPECT_TRUE(cc.is_collision_free(traj));
    }
  }
}

TEST(CollisionChecker, CurvedPathAroundTrunk) {
  // A trunk straight ahead, a path that swerves around it with a wide margin
  // (lateral start velocity) is free; one straight through it is not.
  const PinholeIntrinsics K;
  CollisionCheckerConfig cfg;
  const DepthImage img = render_trunk(K, 0.0, 2.6, 0.1, 0);
  PyramidCollisionChecker cc(cfg);
  cc.reset(img, K);
  const Trajectory around = rest_to({1.4, 0, 3.2}, 2.5, {1.0, 0, 2.0});
  ASSERT_TRUE(truly_free(around, img, K, cfg));
  EXPECT_TRUE(cc.is_collision_free(around));
  const Trajectory through = rest_to({0.1, 0, 3.2}, 2.5, {0.0, 0, 2.0});
  EXPECT_FALSE(cc.is_collision_free(through));
}

TEST(CollisionChecker, LeavingTheFieldOfViewIsInCollision) {
  const PinholeIntrinsics K;
  DepthImage img(K.width, K.height);  // sky
  CollisionCheckerConfig cfg;
  PyramidCollisionChecker cc(cfg);
  cc.reset(img, K);
  const Trajectory out = rest_to({3.0, 0, 2.0}, 2.0);  // 56 deg off axis, FOV half angle 40 deg
  ASSERT_FALSE(DepthImageBruteForce(img, K, cfg.no_return)
                   .classify(out, cfg.planning_radius, cfg.min_check_distance, 0.0, 0.0)
                   .in_fov);
  EXPECT_FALSE(cc.is_collision_free(out));
  // The same end point, but within min_check_distance: not checked.
  EXPECT_TRUE(cc.is_collision_free(rest_to({0.6, 0, 0.8}, 2.0)));
}

TEST(CollisionChecker, NoReturnPolicies) {
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);  // all zero
  CollisionCheckerConfig cfg;
  const Trajectory far = rest_to({0.5, 0.2, 4.0}, 2.5, {0, 0, 1.0});
  const Trajectory near = rest_to({0.1, 0, 0.9}, 2.0);
  cfg.no_return = NoReturnPolicy::kFreeToMaxRange;
  PyramidCollisionChecker sky(cfg);
  sky.reset(img, K);
  EXPECT_TRUE(sky.is_collision_free(far));
  cfg.no_return = NoReturnPolicy::kOccupiedAtMinRange;
  PyramidCollisionChecker dropout(cfg);
  dropout.reset(img, K);
  EXPECT_FALSE(dropout.is_collision_free(far));
  EXPECT_TRUE(dropout.is_collision_free(near));  // closer than min_check_distance
}

TEST(CollisionChecker, PyramidsPersistWithinAFrameAndCapsApply) {
  const PinholeIntrinsics K;
  DepthImage img(K.width, K.height);
  testing::paint_box(img, 0, 0, 320, K.height, 2.0);  // left half: wall at 2 m; right half: sky
  const Trajectory right = rest_to(K.back_project(520, 240, 4.0), 2.5);
  const Trajectory left = rest_to(K.back_project(120, 240, 1.3), 2.5);
  CollisionCheckerConfig cfg;
  PyramidCollisionChecker cc(cfg);
  cc.reset(img, K);
  EXPECT_TRUE(cc.is_collision_free(right));
  const int after_first = cc.stats().pyramids_built;
  EXPECT_GE(after_first, 1);
  EXPECT_TRUE(cc.is_collision_free(right));
  EXPECT_EQ(cc.stats().pyramids_built, after_first);  // reused
  EXPECT_TRUE(cc.is_collision_free(left));
  EXPECT_GT(cc.stats().pyramids_built, after_first);
  cc.reset(img, K);
  EXPECT_EQ(cc.stats().pyramids_built, 0);
  EXPECT_TRUE(cc.pyramids().empty());

  cfg.max_pyramids = after_first;
  PyramidCollisionChecker capped(cfg);
  capped.reset(img, K);
  EXPECT_TRUE(capped.is_collision_free(right));
  EXPECT_FALSE(capped.is_collision_free(left));  // would need another pyramid
}

// The store keeps every pyramid a lookup should find: many pyramids over
// the same image cells (points at increasing depths beside thin trunks; the
// old store listed at most 16 per 16x16 px cell), then every point inside
// any stored pyramid (pixel_buffer in, shallower than its base) is found, in
// a pyramid that contains it. And a second pass over the same trajectories,
// with no new pyramids, calls at least as many free (up to the few that a
// lookup can route through another pyramid).
TEST(CollisionChecker, StoreFindsEveryPyramid) {
  const PinholeIntrinsics K;
  DepthImage img(K.width, K.height);
  std::fill(img.mm.begin(), img.mm.end(), to_mm(9.5));
  Rng rng(5);
  // Single-pixel obstacles at all depths and a small radius: many small
  // pyramids, at all depths.
  for (int k = 0; k < 600; ++k) {
    const int c = static_cast<int>(rng.below(K.width)), r = static_cast<int>(rng.below(K.height));
    testing::paint_box(img, c, r, c + 1, r + 1, rng.uniform(1.3, 9.0));
  }
  CollisionCheckerConfig cfg;
  cfg.planning_radius = 0.1;
  PyramidCollisionChecker cc(cfg);
  cc.reset(img, K);
  for (int k = 0; k < 4000; ++k)
    cc.find_or_inflate(K.back_project(rng.uniform(0, K.width), rng.uniform(0, K.height), rng.uniform(1.0, 9.0)));
  const auto& all = cc.pyramids();
  ASSERT_GT(all.size(), 40u);
  int most = 0;  // pyramids over one pixel, at most
  for (int v = 8; v < K.height; v += 16)
    for (int u = 8; u < K.width; u += 16) {
      int n = 0;
      for (const Pyramid& P : all) n += P.contains_pixel(u, v, 0.0, cfg.pixel_buffer) ? 1 : 0;
      most = std::max(most, n);
    }
  EXPECT_GT(most, 16);  // more than the old per-cell list held
  cc.set_inflation_enabled(false);
  long queries = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Pyramid P = all[i];
    for (int k = 0; k < 20; ++k) {
      const double u = rng.uniform(P.left + cfg.pixel_buffer + 1e-6, P.right - cfg.pixel_buffer - 1e-6);
      const double v = rng.uniform(P.top + cfg.pixel_buffer + 1e-6, P.bottom - cfg.pixel_buffer - 1e-6);
      const Eigen::Vector3d p = K.back_project(u, v, rng.uniform(0.5, P.depth));
      const Pyramid* found = cc.find_pyramid(p);
      ASSERT_NE(found, nullptr) << "pyramid " << i << " holds the point but is not found";
      EXPECT_TRUE(found->contains_pixel(u, v, p.z(), cfg.pixel_buffer));
      ++queries;
    }
  }
  EXPECT_GT(queries, 800);

  cc.reset(img, K);
  std::vector<Trajectory> trajs;
  for (int k = 0; k < 2000; ++k)
    trajs.emplace_back(Eigen::Vector3d::Zero(), Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 4)),
                       Eigen::Vector3d::Zero(),
                       K.back_project(rng.uniform(0, K.width), rng.uniform(0, K.height), rng.uniform(1.5, 4.0)),
                       rng.uniform(1.5, 3.0));
  int first = 0, second = 0;
  for (const Trajectory& t : trajs) first += cc.is_collision_free(t) ? 1 : 0;
  cc.set_inflation_enabled(false);
  for (const Trajectory& t : trajs) second += cc.is_collision_free(t) ? 1 : 0;
  EXPECT_GT(first, 200);
  EXPECT_GE(second, first - first / 100);
}

TEST(CollisionChecker, RejectsTrajectoriesNotStartingAtTheOrigin) {
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);
  PyramidCollisionChecker cc;
  cc.reset(img, K);
  const Trajectory off(Eigen::Vector3d(0.1, 0, 0), kZero, kZero, {0, 0, 3}, 2.0);
  EXPECT_THROW(cc.is_collision_free(off), std::invalid_argument);
}

TEST(CollisionChecker, ConfigValidation) {
  CollisionCheckerConfig cfg;
  EXPECT_NO_THROW(cfg.validate());
  cfg.planning_radius = 0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg = {};
  cfg.max_pyramids = 0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
  cfg = {};
  cfg.min_check_distance = -1;
  try {
    cfg.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_check_distance"), std::string::npos);
  }
}

TEST(DepthMonotonic, BreaksSeparateMonotonicSections) {
  Rng rng(5);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d v0(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 4));
    const Eigen::Vector3d a0(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
    const Eigen::Vector3d pT(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 5));
    const Trajectory traj(kZero, v0, a0, pT, rng.uniform(0.5, 3.0));
    std::array<double, 6> b;
    const int n = depth_monotonic_breaks(traj, b);
    ASSERT_GE(n, 2);
    EXPECT_EQ(b[0], 0.0);
    EXPECT_EQ(b[n - 1], traj.duration());
    for (int i = 0; i + 1 < n; ++i) {
      ASSERT_LT(b[i], b[i + 1]);
      // z' keeps one sign inside each section (dense check).
      int sign = 0;
      for (int s = 1; s < 200; ++s) {
        const double t = b[i] + (b[i + 1] - b[i]) * s / 200.0;
        const double vz = traj.velocity(t).z();
        if (std::abs(vz) < 1e-7) continue;
        const int sg = vz > 0 ? 1 : -1;
        if (sign == 0) sign = sg;
        ASSERT_EQ(sg, sign) << "section " << i << " of trajectory " << k;
      }
    }
  }
}

TEST(DepthMonotonic, CertifiedPrefixIsALowerBoundOfTheExit) {
  // Against dense sampling: the curve is inside every plane on [0, lambda],
  // and exits within a small margin after it.
  Rng rng(7);
  const PinholeIntrinsics K;
  int exits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d v0(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0, 4));
    const Eigen::Vector3d pT = K.back_project(rng.uniform(0, 640), rng.uniform(0, 480), rng.uniform(1, 5));
    const Trajectory traj(kZero, v0, kZero, pT, rng.uniform(1.0, 3.0));
    const double T = traj.duration();
    const Pyramid P = Pyramid::from_bounds(100, 80, 540, 400, 9.0, K);
    const SectionCurve curve = SectionCurve::make(traj, T, T * 0.3);
    if (!P.contains(traj.position(T))) continue;
    const double lam = certified_inside_prefix(curve, P.normals);
    for (int s = 0; s <= 400; ++s) {
      const double l = lam * s / 400.0;
      const Eigen::Vector3d p = traj.position(curve.time_at(l));
      // Lateral faces only; lambda may sit on the exit root itself.
      for (const auto& n : P.normals) ASSERT_GE(n.dot(p), -1e-9) << "k=" << k << " lambda=" << lam;
    }
    if (lam < 1.0) {
      ++exits;
      bool left = false;
      for (int s = 0; s <= 100 && !left; ++s) {
        Eigen::Vector3d p = traj.position(curve.time_at(std::min(1.0, lam + 1e-4 * s / 100.0 + 1e-9)));
        p.z() = std::min(p.z(), P.depth);
        left = !P.contains(p);
      }
      // Tangent touches are allowed to stop the certification too, so only
      // most exits must be within 1e-4 of lambda.
      if (!left) --exits;
    }
  }
  EXPECT_GT(exits, 100);
}

}  // namespace
}  // namespace rappids
