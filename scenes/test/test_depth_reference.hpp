#pragma once
// Independent reference ray casting for the renderer's tests, in double
// precision and by a different method than the renderer: a frustum or a
// sphere is convex, so along a ray the "inside" function
//   g(t) = max(|p_perp| - r(s), -s, s - L)    (frustum)
//   g(t) = |p - c| - r                        (sphere)
// is convex in t and <= 0 exactly inside; its minimum is found by golden
// section search and the first crossing of 0 by bisection. No quadratic
// is solved.
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "scenes/forest.hpp"
#include "scenes/shapes.hpp"

namespace rappids::testing {

struct ReferenceHit {
  std::optional<double> t;  ///< first surface crossing in (0, tmax], if any
  double min_g = 0.0;       ///< min of g over [0, tmax]: near 0 means a grazing ray (ambiguous)
  double t_of_min = 0.0;
};

/// First crossing of a convex g along [0, tmax]. The origin is assumed
/// outside (g(0) > 0); if it is inside, the exit point is returned.
inline ReferenceHit first_hit_convex(const std::function<double(double)>& g, double tmax) {
  ReferenceHit out;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = tmax;
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double g1 = g(x1), g2 = g(x2);
  for (int it = 0; it < 90; ++it) {
    if (g1 <= g2) {
      hi = x2; x2 = x1; g2 = g1; x1 = hi - phi * (hi - lo); g1 = g(x1);
    } else {
      lo = x1; x1 = x2; g1 = g2; x2 = lo + phi * (hi - lo); g2 = g(x2);
    }
  }
  double tm = 0.5 * (lo + hi), gm = g(tm);
  const double g0 = g(0.0), gmax = g(tmax);
  if (g0 < gm) { tm = 0.0; gm = g0; }
  if (gmax < gm) { tm = tmax; gm = gmax; }
  out.t_of_min = tm;
  out.min_g = gm;
  auto bisect = [&](double a, double b) {  // g(a) and g(b) of opposite signs
    const bool a_pos = g(a) > 0.0;
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (a + b);
      if ((g(m) > 0.0) == a_pos) a = m; else b = m;
    }
    return 0.5 * (a + b);
  };
  if (g0 > 0.0) {
    if (g(out.t_of_min) <= 0.0) out.t = bisect(0.0, out.t_of_min);
  } else if (gmax > 0.0) {
    out.t = bisect(out.t_of_min, tmax);
  }
  return out;
}

inline std::function<double(double)> cone_inside_fn(const Cone& c, const Eigen::Vector3d& o,
                                                    const Eigen::Vector3d& d) {
  const Eigen::Vector3d axis = c.b - c.a;
  const double len = axis.norm();
  const Eigen::Vector3d w = axis / len;
  return [=](double t) {
    const Eigen::Vector3d p = o + t * d - c.a;
    const double s = p.dot(w);
    const double radial = (p - s * w).norm();
    const double r = c.ra + (c.rb - c.ra) * s / len;
    return std::max({radial - r, -s, s - len});
  };
}

inline std::function<double(double)> sphere_inside_fn(const Sphere& sp, const Eigen::Vector3d& o,
                                                      const Eigen::Vector3d& d) {
  return [=](double t) { return (o + t * d - sp.center).norm() - sp.radius; };
}

/// Distance from the line o + t d (t >= 0, |d| arbitrary) to point c, as a
/// cheap reject test: a ray that passes farther than a bounding radius misses.
inline double ray_point_distance(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& c) {
  const double t = std::max(0.0, (c - o).dot(d) / d.squaredNorm());
  return (o + t * d - c).norm();
}

inline ReferenceHit reference_cone(const Cone& c, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tmax) {
  const Eigen::Vector3d mid = 0.5 * (c.a + c.b);
  const double bound = 0.5 * (c.b - c.a).norm() + std::max(c.ra, c.rb) + 1e-6;
  if (ray_point_distance(o, d, mid) > bound * 1.01 + 1e-3) {
    ReferenceHit miss;
    miss.min_g = std::numeric_limits<double>::infinity();
    return miss;
  }
  return first_hit_convex(cone_inside_fn(c, o, d), tmax);
}

inline ReferenceHit reference_sphere(const Sphere& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                     double tmax) {
  if (ray_point_distance(o, d, s.center) > s.radius * 1.01 + 1e-3) {
    ReferenceHit miss;
    miss.min_g = std::numeric_limits<double>::infinity();
    return miss;
  }
  return first_hit_convex(sphere_inside_fn(s, o, d), tmax);
}

struct GroundHit {
  std::optional<double> t;  ///< first crossing in (0, tmax]
  double min_clearance = std::numeric_limits<double>::infinity();  ///< smallest local minimum of |height above ground| before it
};

/// First crossing of the ground surface Ground::height by marching in steps
/// of `step` (in t) and bisecting; for gentle height fields. A small
/// min_clearance flags a grazing ray (a crossing may hide between steps).
inline GroundHit reference_ground_hit(const Ground& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double tmax, double step = 0.002) {
  auto f = [&](double t) {
    const Eigen::Vector3d p = o + t * d;
    return p.z() - g.height(p.x(), p.y());
  };
  GroundHit out;
  double t0 = 0.0, f0 = f(0.0), f_prev = f0;
  while (t0 < tmax) {
    const double t1 = std::min(tmax, t0 + step), f1 = f(t1);
    if ((f0 > 0.0) != (f1 > 0.0)) {
      double a = t0, b = t1;
      for (int it = 0; it < 100; ++it) {
        const double m = 0.5 * (a + b);
        if ((f(m) > 0.0) == (f0 > 0.0)) a = m; else b = m;
      }
      out.t = 0.5 * (a + b);
      return out;
    }
    // A local minimum of |f| that does not cross: the ray skims the surface.
    if (std::abs(f0) <= std::abs(f_prev) && std::abs(f0) <= std::abs(f1))
      out.min_clearance = std::min(out.min_clearance, std::abs(f0));
    f_prev = f0;
    t0 = t1;
    f0 = f1;
  }
  return out;
}

inline std::optional<double> reference_ground(const Ground& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                              double tmax, double step = 0.002) {
  return reference_ground_hit(g, o, d, tmax, step).t;
}

}  // namespace rappids::testing
