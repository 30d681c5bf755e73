// Conservativeness of the pyramid collision checker on depth images of random
// forests rendered by scenes/ (DepthCamera on an EmbreeScene), by brute force:
// over >= 10^4 random trajectories (medium and dense presets, several poses
// each, both no-return policies), no trajectory the checker calls free
//   (1) leaves the field of view beyond min_check_distance,
//   (2) comes closer than planning_radius - 1 mm to any observed depth point
//       (every pixel with a return, back-projected through its centre; under
//       the dropout policy also every no-return pixel at min_range), sampled
//       at <= 1 cm along the path from min_check_distance on, or
//   (3) comes closer to the world's true geometry (GroundTruth::clearance)
//       than min(planning_radius - 2 cm, its distance to the FOV border) at
//       any observed sample: in the FOV and in front of its pixel's depth (a
//       no-return pixel counts as seeing free space to max_range under the
//       sky policy and as unobserved under the dropout policy).
// Why (3) has that bound: geometry nearer to the sample than its distance to
// the FOV border lies inside the FOV, so the camera sees or occludes it; the
// checker keeps planning_radius from what pixel-centre rays see and hide,
// and true surfaces lie within about one pixel footprint (z / f: <= 1.6 cm at
// the <= 6 m that matters here) of a pixel-centre ray that sees or hides
// them. Hence the 2 cm tolerance. Geometry thinner than a pixel footprint
// can fall between pixel-centre rays entirely; such samples are reported
// separately (nearest surface a cone whose local diameter is below 1.5 pixel
// footprints at that depth) and must stay rare. The brute forces here are
// written independently of planners/ (a 3-D grid of points; sphere tracing
// with the exact speed bound).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planners/collision_checker.hpp"
#include "planners/velocity_admissibility.hpp"
#include "scenes/depth_camera.hpp"
#include "scenes/embree_device.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

/// Observed depth points in a uniform 3-D grid (compressed rows per cell).
class PointGrid {
 public:
  PointGrid(const DepthImage& img, const PinholeIntrinsics& K, NoReturnPolicy policy, double cell) : cell_(cell) {
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        double d = img.depth_m(x, y);
        if (d == 0.0) {
          if (policy == NoReturnPolicy::kFreeToMaxRange) continue;
          d = K.min_range;
        }
        pts_.push_back(K.back_project(x + 0.5, y + 0.5, d));
      }
    lo_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo_;
    for (const auto& p : pts_) {
      lo_ = lo_.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (pts_.empty()) lo_ = hi = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) n_[i] = static_cast<int>(std::floor((hi[i] - lo_[i]) / cell_)) + 1;
    start_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
    std::vector<std::size_t> key(pts_.size());
    for (std::size_t k = 0; k < pts_.size(); ++k) {
      key[k] = index(cell_of(pts_[k]));
      ++start_[key[k] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    sorted_.resize(pts_.size());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < pts_.size(); ++k) sorted_[fill[key[k]]++] = pts_[k];
  }

  std::size_t size() const { return pts_.size(); }

  /// Distance from p to the nearest point, or `cap` if none is nearer.
  double nearest(const Eigen::Vector3d& p, double cap) const {
    double best2 = cap * cap;
    const Eigen::Vector3i c0 = cell_of(p - Eigen::Vector3d::Constant(cap)).cwiseMax(0);
    const Eigen::Vector3i c1 = cell_of(p + Eigen::Vector3d::Constant(cap)).cwiseMin(n_ - Eigen::Vector3i::Ones());
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x) {
          // Skip cells whose box is farther than the best so far.
          const Eigen::Vector3d bmin = lo_ + cell_ * Eigen::Vector3d(x, y, z);
          const Eigen::Vector3d gap = (bmin - p).cwiseMax(p - bmin - Eigen::Vector3d::Constant(cell_)).cwiseMax(0.0);
          if (gap.squaredNorm() >= best2) continue;
          const std::size_t c = index({x, y, z});
          for (std::size_t k = start_[c]; k < start_[c + 1]; ++k)
            best2 = std::min(best2, (sorted_[k] - p).squaredNorm());
        }
    return std::sqrt(best2);
  }

 private:
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d g = ((p - lo_) / cell_).array().floor();
    return g.cwiseMax(-1.0).cwiseMin(1e6).cast<int>();
  }
  std::size_t index(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c[2]) * n_[1] + c[1]) * n_[0] + c[0];
  }
  double cell_;
  Eigen::Vector3d lo_;
  Eigen::Vector3i n_;
  std::vector<Eigen::Vector3d> pts_, sorted_;
  std::vector<std::size_t> start_;
};

/// Distance from p_C (inside the FOV) to the FOV's border planes, 0 outside.
double fov_distance(const Eigen::Vector3d& p, const PinholeIntrinsics& K) {
  const double aL = -K.cx / K.fx, aR = (K.width - K.cx) / K.fx;
  const double bT = -K.cy / K.fy, bB = (K.height - K.cy) / K.fy;
  const double d = std::min({(p.x() - aL * p.z()) / std::sqrt(1 + aL * aL),
                             (aR * p.z() - p.x()) / std::sqrt(1 + aR * aR),
                             (p.y() - bT * p.z()) / std::sqrt(1 + bT * bT),
                             (bB * p.z() - p.y()) / std::sqrt(1 + bB * bB)});
  return std::max(0.0, d);
}

/// Local radius of cone `c` at the axial position nearest to p.
double cone_radius_near(const Cone& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = c.b - c.a;
  const double s = std::clamp((p - c.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return c.ra + s * (c.rb - c.ra);
}

struct Stats {
  long trajectories = 0, called_free = 0, observed_samples = 0, thin_geometry_samples = 0;
  double min_point_distance = std::numeric_limits<double>::infinity();
  double min_gt_margin = std::numeric_limits<double>::infinity();  // clearance - required, observed samples
};

struct Case {
  std::string preset;
  CollisionCheckerConfig cfg;
  std::uint64_t seed;
  int forests, poses, states, per_state;
  double pitch = 0.0;        ///< camera pitched down by this [rad] (body pitch)
  double max_range = 10.0;   ///< sensor range [m]
  int zero_blocks = 0;       ///< 4x4 pixel blocks set to 0 (no return) after rendering
  double row_max = 1.05;     ///< end points at image rows in [-0.05, row_max] x height
  double trunk_radius_max = 0.0;  ///< > 0: trunk radii U(trunk_radius_max / 2, trunk_radius_max) [m]
  bool corners = false;      ///< end points in the four corner squares (a fifth of each side)
};

constexpr double kPointTol = 1e-3;  // [m] sampling tolerance against observed points
constexpr double kTruthTol = 0.02;  // [m] pixel discretisation tolerance against the true geometry

void run_case(const Case& cs, Stats& st) {
  DepthCameraSpec cam_spec;  // D435i 640x480, default mount: looks along body x, noise off
  cam_spec.intrinsics.max_range = cs.max_range;
  const PinholeIntrinsics K = cam_spec.intrinsics;
  const double r = cs.cfg.planning_radius, m = cs.cfg.min_check_distance;
  const EmbreeDevice device;
  DepthCamera camera(cam_spec);
  PyramidCollisionChecker checker(cs.cfg);
  for (int f = 0; f < cs.forests; ++f) {
    const std::uint64_t forest_seed = derive_seed({cs.seed, static_cast<std::uint64_t>(f)});
    ForestSpec spec = ForestSpec::preset(cs.preset);
    if (cs.trunk_radius_max > 0.0) spec.trunk_radius = {cs.trunk_radius_max / 2, cs.trunk_radius_max};
    const GroundTruth truth(generate_forest(spec, forest_seed).geometry);
    const EmbreeScene scene(truth.geometry(), device);
    Rng rng(derive_seed({cs.seed, static_cast<std::uint64_t>(f), 77}));
    for (int pose = 0; pose < cs.poses; ++pose) {
      // A body pose 1 m above the ground with >= 0.6 m clearance, yawed a
      // little (and pitched down by cs.pitch).
      Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
      for (int attempt = 0;; ++attempt) {
        ASSERT_LT(attempt, 10000) << "no free pose";
        const double x = rng.uniform(3.0, 25.0), y = rng.uniform(-5.0, 5.0);
        const Eigen::Vector3d p(x, y, truth.geometry().ground.height(x, y) + 1.0);
        if (truth.clearance(p) < 0.6) continue;
        X_WB = Eigen::Translation3d(p) * Eigen::AngleAxisd(rng.uniform(-0.5, 0.5), Eigen::Vector3d::UnitZ()) *
               Eigen::AngleAxisd(cs.pitch, Eigen::Vector3d::UnitY());
        break;
      }
      DepthImage img = camera.render(scene, X_WB, 0);
      const Eigen::Isometry3d X_WC = camera.camera_pose(X_WB);
      for (int b = 0; b < cs.zero_blocks; ++b) {
        const int u0 = static_cast<int>(rng.below(K.width - 4)), v0 = static_cast<int>(rng.below(K.height - 4));
        for (int v = v0; v < v0 + 4; ++v)
          for (int u = u0; u < u0 + 4; ++u) img.at(u, v) = 0;
      }
      const std::string where = cs.preset + " forest " + std::to_string(f) + " pose " + std::to_string(pose);

      // Control: the rendered points lie on the true geometry (frames and
      // z-depth consistent between the camera, this test and GroundTruth).
      int controls = 0;
      for (int k = 0; k < 4000 && controls < 100; ++k) {
        const int u = static_cast<int>(rng.below(K.width)), v = static_cast<int>(rng.below(K.height));
        if (img.at(u, v) == 0) continue;
        ++controls;
        const Eigen::Vector3d q_W = X_WC * K.back_project(u + 0.5, v + 0.5, img.depth_m(u, v));
        ASSERT_LT(truth.clearance(q_W), 2e-3) << where << " pixel " << u << "," << v;
      }
      ASSERT_GT(controls, 50) << where;

      const PointGrid grid(img, K, cs.cfg.no_return, 0.25);
      checker.reset(img, K);
      for (int s = 0; s < cs.states; ++s) {
        const Eigen::Vector3d v0(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0, 4));
        const Eigen::Vector3d a0(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1));
        for (int k = 0; k < cs.per_state; ++k) {
          double su = rng.uniform(-0.05, 1.05), sv = rng.uniform(-0.05, cs.row_max);
          if (cs.corners) {  // a corner square: [-0.05, 0.2) or (0.8, 1.05] on both axes
            su = rng.uniform(-0.05, 0.2);
            sv = rng.uniform(-0.05, 0.2);
            if (rng.uniform() < 0.5) su = 1.0 - su;
            if (rng.uniform() < 0.5) sv = 1.0 - sv;
          }
          const Eigen::Vector3d pT = K.back_project(su * K.width, sv * K.height, rng.uniform(1.0, 5.0));
          const Trajectory traj(Eigen::Vector3d::Zero(), v0, a0, pT, rng.uniform(1.0, 3.0));
          ++st.trajectories;
          if (!checker.is_collision_free(traj)) continue;
          ++st.called_free;
          const std::string id = where + " state " + std::to_string(s) + " v0 " + std::to_string(v0.x()) + " " +
                                 std::to_string(v0.y()) + " " + std::to_string(v0.z()) + " a0 " +
                                 std::to_string(a0.x()) + " " + std::to_string(a0.y()) + " " +
                                 std::to_string(a0.z()) + " pT " + std::to_string(pT.x()) + " " +
                                 std::to_string(pT.y()) + " " + std::to_string(pT.z()) + " T " +
                                 std::to_string(traj.duration());
          const double T = traj.duration();
          const double vmax = max_abs_axis_velocity(traj).norm() * (1 + 1e-9) + 1e-9;
          const double dt = 0.01 / vmax;  // <= 1 cm of path between samples
          double t_points = 0.0, t_truth = 0.0;
          for (double t = 0.0; t <= T; t += dt) {
            const Eigen::Vector3d p = traj.position(t);
            if (p.z() < m) continue;
            // (1) field of view
            const Eigen::Vector2d uv = K.project(p);
            ASSERT_TRUE(uv.x() >= 0 && uv.x() <= K.width && uv.y() >= 0 && uv.y() <= K.height)
                << "leaves the FOV at t " << t << ": " << id;
            // (2) observed points, sphere tracing: points within
            // (D - (r - tol)) of p cannot be nearer than r - tol.
            if (t >= t_points) {
              const double D = grid.nearest(p, r + 0.3);
              st.min_point_distance = std::min(st.min_point_distance, D);
              ASSERT_GE(D, r - kPointTol) << "near an observed point at t " << t << " p_C " << p.transpose()
                                          << ": " << id;
              t_points = t + (D - (r - kPointTol)) / vmax;
            }
            // (3) true geometry at observed samples (margin is 2-Lipschitz).
            const int u = std::min(K.width - 1, static_cast<int>(uv.x()));
            const int v = std::min(K.height - 1, static_cast<int>(uv.y()));
            const double d = img.depth_m(u, v);
            const bool observed = d == 0.0 ? cs.cfg.no_return == NoReturnPolicy::kFreeToMaxRange &&
                                                 p.z() < K.max_range
                                           : p.z() < d;
            if (observed) ++st.observed_samples;
            if (t >= t_truth) {
              const Eigen::Vector3d p_W = X_WC * p;
              const NearestSurface ns = truth.nearest(p_W);
              const double required = std::min(r - kTruthTol, fov_distance(p, K));
              const double margin = ns.distance - required;
              if (observed) {
                st.min_gt_margin = std::min(st.min_gt_margin, margin);
                if (margin < 0.0) {
                  bool thin = false;
                  if (ns.kind == SurfaceKind::kCone) {
                    const double footprint = p.z() / K.fx;  // [m] per pixel, about the depth of the surface
                    thin = 2.0 * cone_radius_near(truth.geometry().cones[ns.index], p_W) < 1.5 * footprint;
                  }
                  if (thin) {
                    ++st.thin_geometry_samples;
                  } else {
                    FAIL() << "true clearance " << ns.distance << " < " << required << " (surface kind "
                           << static_cast<int>(ns.kind) << " index " << ns.index << ") at t " << t << " p_C "
                           << p.transpose() << " p_W " << p_W.transpose() << ": " << id;
                  }
                }
              }
              t_truth = margin > 0.0 ? t + margin / (2.0 * vmax) : t;
            }
          }
        }
      }
    }
  }
}

void report(const char* name, const Stats& st) {
  std::printf("%s: %ld trajectories, %ld called free, min distance to observed points %.4f m, "
              "%ld observed samples, min true-clearance margin %.4f m, %ld samples near sub-pixel geometry\n",
              name, st.trajectories, st.called_free, st.min_point_distance, st.observed_samples, st.min_gt_margin,
              st.thin_geometry_samples);
}

CollisionCheckerConfig config(double radius, NoReturnPolicy policy) {
  CollisionCheckerConfig c;
  c.planning_radius = radius;
  c.no_return = policy;
  return c;
}

TEST(CollisionForest, CalledFreeIsFreeSkyPolicy) {
  Stats st;
  run_case({"medium", config(0.6, NoReturnPolicy::kFreeToMaxRange), 11, 4, 3, 4, 150}, st);
  run_case({"dense", config(0.46, NoReturnPolicy::kFreeToMaxRange), 12, 4, 3, 4, 150}, st);
  report("sky", st);
  EXPECT_GE(st.trajectories, 10000);
  EXPECT_GT(st.called_free, st.trajectories / 20);      // the property is not vacuous
  EXPECT_GT(st.observed_samples, 10 * st.called_free);  // samples actually compared with the truth
  EXPECT_LE(st.thin_geometry_samples, st.observed_samples / 1000);
}

// The largest-area inflation's hard cases: wide pyramids beside thin trunks
// (3-6 cm radius, sparse forest), ground-plane images (camera pitched down
// 25 degrees, the ground fills the lower image and every pyramid's bottom
// face is set by it), and end points in the image corners (with and without
// a FOV clearance), under the sky policy.
TEST(CollisionForest, CalledFreeIsFreeHardCases) {
  Stats st;
  const double pitch = 25.0 * 3.14159265358979323846 / 180.0;
  Case thin{"sparse", config(0.6, NoReturnPolicy::kFreeToMaxRange), 31, 3, 3, 4, 150};
  thin.trunk_radius_max = 0.06;
  run_case(thin, st);
  Case ground{"medium", config(0.46, NoReturnPolicy::kFreeToMaxRange), 32, 3, 3, 4, 150, pitch, 20.0};
  run_case(ground, st);
  Case corners{"dense", config(0.6, NoReturnPolicy::kFreeToMaxRange), 33, 2, 3, 4, 150};
  corners.corners = true;
  run_case(corners, st);
  CollisionCheckerConfig b = config(0.46, NoReturnPolicy::kFreeToMaxRange);
  b.fov_clearance = 0.26;
  Case corners_b{"medium", b, 34, 2, 3, 4, 150};
  corners_b.corners = true;
  run_case(corners_b, st);
  report("hard cases", st);
  EXPECT_GE(st.trajectories, 10000);
  EXPECT_GT(st.called_free, st.trajectories / 20);
  EXPECT_GT(st.observed_samples, 10 * st.called_free);
  EXPECT_LE(st.thin_geometry_samples, st.observed_samples / 1000);
}

// Under the dropout policy every no-return pixel hides an obstacle at
// min_range, so a level camera seeing sky has no free space at all: here the
// camera is pitched down 34 degrees (just past half the vertical FOV) with a
// 40 m range, so every pixel sees ground or trees, and a few 4x4 blocks of
// pixels are then dropped (no return) to exercise the policy; end points lie
// in the upper 65 % of the image (below that the ground is too close).
TEST(CollisionForest, CalledFreeIsFreeDropoutPolicy) {
  Stats st;
  const double pitch = 34.0 * 3.14159265358979323846 / 180.0;
  run_case({"medium", config(0.6, NoReturnPolicy::kOccupiedAtMinRange), 21, 3, 3, 4, 150, pitch, 40.0, 1, 0.6}, st);
  run_case({"dense", config(0.46, NoReturnPolicy::kOccupiedAtMinRange), 22, 3, 3, 4, 150, pitch, 40.0, 1, 0.6}, st);
  report("dropout", st);
  EXPECT_GE(st.trajectories, 10000);
  EXPECT_GE(st.called_free, 100);  // few: the camera sees mostly ground close by
  EXPECT_LE(st.thin_geometry_samples, st.observed_samples / 1000);
}

// The brute forces can fail: a trajectory ending on an observed point is
// within 0 of it; the nearest-point query agrees with a linear scan.
TEST(CollisionForest, BruteForceDetectsContact) {
  const PinholeIntrinsics K;
  const EmbreeDevice device;
  const GroundTruth truth(generate_forest(ForestSpec::preset("dense"), 5).geometry);
  const EmbreeScene scene(truth.geometry(), device);
  DepthCamera camera;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(10.0, 0.0, 1.0);
  const DepthImage img = camera.render(scene, X_WB, 0);
  const PointGrid grid(img, K, NoReturnPolicy::kFreeToMaxRange, 0.25);
  std::vector<Eigen::Vector3d> pts;
  for (int y = 0; y < img.height; y += 3)
    for (int x = 0; x < img.width; x += 3)
      if (img.at(x, y) != 0) pts.push_back(K.back_project(x + 0.5, y + 0.5, img.depth_m(x, y)));
  ASSERT_GT(pts.size(), 1000u);
  Rng rng(9);
  int contacts = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d& q = pts[rng.below(pts.size())];
    if (q.z() < 1.5 || q.z() > 5.0) continue;
    EXPECT_LT(grid.nearest(q, 0.5), 1e-12);
    ++contacts;
    // Against a linear scan of all pixels, at a random offset.
    const Eigen::Vector3d p = q + Eigen::Vector3d(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4));
    double best = 0.6;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (img.at(x, y) != 0)
          best = std::min(best, (K.back_project(x + 0.5, y + 0.5, img.depth_m(x, y)) - p).norm());
    EXPECT_NEAR(grid.nearest(p, 0.6), best, 1e-12);
    if (k > 60) break;
  }
  EXPECT_GT(contacts, 10);
  // And the checker does call a trajectory through an observed point in collision.
  PyramidCollisionChecker checker(config(0.46, NoReturnPolicy::kFreeToMaxRange));
  checker.reset(img, K);
  int through = 0, called_free = 0;
  for (const Eigen::Vector3d& q : pts) {
    if (q.z() < 1.6 || q.z() > 4.0 || through >= 200) continue;
    ++through;
    const Trajectory traj(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), q, 2.0);
    called_free += checker.is_collision_free(traj) ? 1 : 0;
  }
  EXPECT_GT(through, 50);
  EXPECT_EQ(called_free, 0);
}

}  // namespace
}  // namespace rappids
