#pragma once
// Test helpers for the pyramid tests: synthetic depth images and brute-force
// clearance measurements (independent of the code under test).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "planners/pyramid.hpp"
#include "planners/trajectory.hpp"
#include "scenes/camera_model.hpp"
#include "scenes/random.hpp"

namespace rappids::testing {

inline std::uint16_t to_mm(double d) { return static_cast<std::uint16_t>(std::lround(d * 1000.0)); }

/// Paints a strip of the given metric width (at its depth) through pixel
/// (cu, cv) at angle theta [rad] (min-depth composition).
inline void paint_strip(DepthImage& img, const PinholeIntrinsics& K, double cu, double cv, double theta,
                        double width_m, double depth) {
  const double half_px = 0.5 * K.fx * width_m / depth;
  const double nx = -std::sin(theta), ny = std::cos(theta);
  const std::uint16_t mm = to_mm(depth);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double dist = (x + 0.5 - cu) * nx + (y + 0.5 - cv) * ny;
      if (std::abs(dist) <= half_px) {
        std::uint16_t& p = img.at(x, y);
        if (p == 0 || mm < p) p = mm;
      }
    }
}

/// Paints an axis-aligned pixel box [c0, c1) x [r0, r1) at a depth.
inline void paint_box(DepthImage& img, int c0, int r0, int c1, int r1, double depth) {
  const std::uint16_t mm = to_mm(depth);
  for (int y = std::max(0, r0); y < std::min(img.height, r1); ++y)
    for (int x = std::max(0, c0); x < std::min(img.width, c1); ++x) {
      std::uint16_t& p = img.at(x, y);
      if (p == 0 || mm < p) p = mm;
    }
}

/// A random scene: optional far background (or sky = 0), 1-4 obstacles
/// (strips of 0.1-0.4 m or boxes) at 1.2-4 m, optional dropout pixels.
inline DepthImage random_scene(const PinholeIntrinsics& K, Rng& rng, bool allow_dropout) {
  DepthImage img(K.width, K.height);
  if (rng.uniform() < 0.5) {
    const std::uint16_t bg = to_mm(rng.uniform(5.0, 9.5));
    std::fill(img.mm.begin(), img.mm.end(), bg);
  }
  const int n = 1 + static_cast<int>(rng.below(4));
  for (int i = 0; i < n; ++i) {
    const double depth = rng.uniform(1.2, 4.0);
    if (rng.uniform() < 0.6) {
      paint_strip(img, K, rng.uniform(0, K.width), rng.uniform(0, K.height), rng.uniform(0, 3.14159),
                  rng.uniform(0.1, 0.4), depth);
    } else {
      const int w = 1 + static_cast<int>(rng.below(K.width / 3));
      const int h = 1 + static_cast<int>(rng.below(K.height / 3));
      const int c0 = static_cast<int>(rng.below(K.width)), r0 = static_cast<int>(rng.below(K.height));
      paint_box(img, c0, r0, c0 + w, r0 + h, depth);
    }
  }
  if (allow_dropout && rng.uniform() < 0.3) {
    const int k = static_cast<int>(rng.below(img.mm.size() / 50));
    for (int i = 0; i < k; ++i) img.mm[rng.below(img.mm.size())] = 0;
  }
  return img;
}

/// Observed depth points (pixel centres of non-zero pixels) in a hash grid.
class ObservedPoints {
 public:
  ObservedPoints(const DepthImage& img, const PinholeIntrinsics& K, double cell) : cell_(cell) {
    std::vector<std::pair<std::int64_t, Eigen::Vector3d>> tmp;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x)
        if (img.at(x, y) != 0) {
          const Eigen::Vector3d q = K.back_project(x + 0.5, y + 0.5, img.depth_m(x, y));
          tmp.emplace_back(key(q), q);
        }
    std::sort(tmp.begin(), tmp.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 0; i < tmp.size(); ++i) {
      pts_.push_back(tmp[i].second);
      auto& range = cells_[tmp[i].first];
      if (range.second == 0) range.first = i;
      range.second = i + 1;
    }
  }
  /// Distance from p to the nearest point, or `cap` if none is closer than cap
  /// (cap must not exceed the cell size).
  double nearest(const Eigen::Vector3d& p, double cap) const {
    double best2 = cap * cap;
    const long ix = fl(p.x()), iy = fl(p.y()), iz = fl(p.z());
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(pack(ix + dx, iy + dy, iz + dz));
          if (it == cells_.end()) continue;
          for (std::size_t i = it->second.first; i < it->second.second; ++i)
            best2 = std::min(best2, (pts_[i] - p).squaredNorm());
        }
    return std::sqrt(best2);
  }
  double cell() const { return cell_; }

 private:
  long fl(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  static std::int64_t pack(long x, long y, long z) {
    return ((x + 100000) * 200003LL + (y + 100000)) * 200003LL + (z + 100000);
  }
  std::int64_t key(const Eigen::Vector3d& q) const { return pack(fl(q.x()), fl(q.y()), fl(q.z())); }
  double cell_;
  std::vector<Eigen::Vector3d> pts_;
  std::unordered_map<std::int64_t, std::pair<std::size_t, std::size_t>> cells_;
};

struct Clearance {
  double min_distance = std::numeric_limits<double>::infinity();  ///< to observed points, z >= m part
  bool leaves_fov = false;  ///< some point with z >= m projects outside the image
};

/// Dense brute force over the part of traj with z >= m: coarse samples with a
/// Lipschitz bound, refined (step fine_dt) where they come within reach.
inline Clearance brute_force_clearance(const Trajectory& traj, const ObservedPoints& pts,
                                       const PinholeIntrinsics& K, double m, double reach,
                                       double fine_dt = 2.5e-4) {
  Clearance out;
  const double T = traj.duration();
  // FOV: fine sampling.
  for (double t = 0.0; t <= T + 1e-12; t += fine_dt) {
    const Eigen::Vector3d p = traj.position(std::min(t, T));
    if (p.z() < m) continue;
    const Eigen::Vector2d uv = K.project(p);
    if (!(uv.x() >= 0 && uv.x() <= K.width && uv.y() >= 0 && uv.y() <= K.height)) out.leaves_fov = true;
  }
  double vmax = 0.0;
  for (double t = 0.0; t <= T + 1e-12; t += 1e-3) vmax = std::max(vmax, traj.velocity(std::min(t, T)).norm());
  vmax = vmax * 1.05 + 1e-3;
  const double h = 0.01;
  const double slack = vmax * h / 2;
  // The grid answers exactly below its cell size, which must cover reach + slack.
  const double cap = pts.cell();
  if (!(reach + slack <= cap)) std::abort();
  for (double tc = 0.0; tc <= T + h / 2; tc += h) {
    const Eigen::Vector3d pc = traj.position(std::min(tc, T));
    if (pc.z() < m - slack) continue;
    if (pts.nearest(pc, cap) - slack >= reach) continue;
    for (double t = std::max(0.0, tc - h / 2); t <= std::min(T, tc + h / 2); t += fine_dt) {
      const Eigen::Vector3d p = traj.position(t);
      if (p.z() < m) continue;
      out.min_distance = std::min(out.min_distance, pts.nearest(p, cap));
    }
  }
  return out;
}

/// Exact distance from q to the pyramid truncated to z in [m, D] (0 inside).
inline double distance_to_truncated_pyramid(const Eigen::Vector3d& q, const Pyramid& P,
                                            const PinholeIntrinsics& K, double m) {
  const double D = P.depth;
  // Constraints n.p >= c.
  std::array<Eigen::Vector3d, 6> n = {P.normals[0], P.normals[1], P.normals[2], P.normals[3],
                                      Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)};
  std::array<double, 6> c = {0, 0, 0, 0, m, -D};
  auto inside = [&](const Eigen::Vector3d& p, int skip) {
    for (int i = 0; i < 6; ++i)
      if (i != skip && n[i].dot(p) < c[i] - 1e-12) return false;
    return true;
  };
  if (inside(q, -1)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d proj = q - (n[i].dot(q) - c[i]) * n[i];
    if (inside(proj, i)) best = std::min(best, (q - proj).norm());
  }
  // Vertices: corners at depth m and D.
  auto corner = [&](int u, int v, double z) { return K.back_project(u, v, z); };
  const int us[4] = {P.left, P.right, P.right, P.left}, vs[4] = {P.top, P.top, P.bottom, P.bottom};
  Eigen::Vector3d near[4], far[4];
  for (int k = 0; k < 4; ++k) {
    near[k] = corner(us[k], vs[k], m);
    far[k] = corner(us[k], vs[k], D);
  }
  auto seg = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - (a + s * ab)).norm());
  };
  for (int k = 0; k < 4; ++k) {
    seg(near[k], far[k]);
    seg(near[k], near[(k + 1) % 4]);
    seg(far[k], far[(k + 1) % 4]);
  }
  return best;
}

/// Smallest distance from the truncated pyramid to the region each obstacle
/// pixel shows or hides (pixel centre and corners, at its depth and behind),
/// over pixels closer than D + r. Zero pixels count per `policy`.
inline double pyramid_clearance(const Pyramid& P, const DepthImage& img, const PinholeIntrinsics& K,
                                double m, double r, NoReturnPolicy policy) {
  double best = std::numeric_limits<double>::infinity();
  const double D = P.depth;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double d = img.depth_m(x, y);
      if (d == 0.0) {
        if (policy == NoReturnPolicy::kFreeToMaxRange) continue;
        d = K.min_range;
      }
      if (d >= D + r) continue;
      const double us[5] = {x + 0.5, x + 0.0, x + 1.0, x + 0.0, x + 1.0};
      const double vs[5] = {y + 0.5, y + 0.0, y + 0.0, y + 1.0, y + 1.0};
      for (int k = 0; k < 5; ++k)
        for (double z = d; z <= D + r; z += 0.25) {
          const Eigen::Vector3d q = K.back_project(us[k], vs[k], z);
          // Cheap lower bound first: the largest half-space violation.
          double lb = std::max(m - q.z(), q.z() - D);
          for (const auto& nn : P.normals) lb = std::max(lb, -nn.dot(q));
          if (lb >= r) continue;
          best = std::min(best, distance_to_truncated_pyramid(q, P, K, m));
        }
    }
  return best;
}

}  // namespace rappids::testing
