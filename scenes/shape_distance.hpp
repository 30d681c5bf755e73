#pragma once
// Exact Euclidean distances from a point to the analytic shapes (header-only,
// inlined into the ground-truth queries). Every distance is that to the
// closed solid: 0 for points inside or on the surface.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "scenes/shapes.hpp"

namespace rappids {

/// Axis-aligned box.
struct Aabb3 {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

/// Tight box of a frustum: the union of the boxes of its two end discs
/// (a disc of radius r and unit normal u spans r * sqrt(1 - u_i^2) along i).
inline Aabb3 cone_aabb(const Cone& c) {
  const Eigen::Vector3d u = (c.b - c.a).normalized();
  const Eigen::Vector3d e = (Eigen::Vector3d::Ones() - u.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  Aabb3 box;
  box.min = (c.a - c.ra * e).cwiseMin(c.b - c.rb * e);
  box.max = (c.a + c.ra * e).cwiseMax(c.b + c.rb * e);
  return box;
}

inline Aabb3 sphere_aabb(const Sphere& s) {
  return {s.center - Eigen::Vector3d::Constant(s.radius), s.center + Eigen::Vector3d::Constant(s.radius)};
}

/// Distance from p to the box (0 inside).
inline double aabb_distance(const Aabb3& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
  return d.norm();
}

/// A Cone with its axis frame precomputed for repeated queries.
struct PreparedCone {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ();  ///< unit axis a -> b
  double length = 1.0;                           ///< |b - a|
  double ra = 0.1;
  double rb = 0.1;

  PreparedCone() = default;
  explicit PreparedCone(const Cone& c)
      : a(c.a), u((c.b - c.a).normalized()), length((c.b - c.a).norm()), ra(c.ra), rb(c.rb) {}
};

/// Distance from a point given in the cone's meridian half-plane, as axial
/// coordinate s (from a along u) and radial distance r >= 0, to the
/// trapezoid (0,0), (0,ra), (L,rb), (L,0): the cone's cross-section. Since
/// the solid is the trapezoid revolved about the axis, this is the 3-D
/// distance to the solid.
inline double cone_distance_sr(double s, double r, double L, double ra, double rb) {
  const double slope = (rb - ra) / L;
  if (s >= 0.0 && s <= L && r <= ra + slope * s) return 0.0;  // inside
  // Caps: the segments s = 0, r in [0, ra] and s = L, r in [0, rb].
  const double dcap_a = std::hypot(s, std::max(r - ra, 0.0));
  const double dcap_b = std::hypot(s - L, std::max(r - rb, 0.0));
  // Lateral side: the segment (0, ra) -> (L, rb).
  const double ex = L, ey = rb - ra;
  const double t = std::clamp((s * ex + (r - ra) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
  const double dside = std::hypot(s - t * ex, r - ra - t * ey);
  return std::min(dside, std::min(dcap_a, dcap_b));
}

inline double cone_distance(const PreparedCone& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d w = p - c.a;
  const double s = w.dot(c.u);
  const double r = (w - s * c.u).norm();
  return cone_distance_sr(s, r, c.length, c.ra, c.rb);
}

inline double cone_distance(const Cone& c, const Eigen::Vector3d& p) { return cone_distance(PreparedCone(c), p); }

inline double sphere_distance(const Sphere& s, const Eigen::Vector3d& p) {
  return std::max((p - s.center).norm() - s.radius, 0.0);
}

/// Distance from p to the closed triangle (a, b, c) (Ericson, Real-Time
/// Collision Detection, 5.1.5: closest point by Voronoi regions).
inline double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (ap - (d1 / (d1 - d3)) * ab).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (ap - (d2 / (d2 - d6)) * ac).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (bp - w * (c - b)).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (ap - v * ab - w * ac).norm();
}

}  // namespace rappids
