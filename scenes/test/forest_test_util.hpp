#pragma once
// Helpers shared by the scenes/ tests (not a test itself).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "scenes/forest.hpp"

namespace rappids::test {

/// Exact (bitwise for doubles) equality of two forests, field by field.
inline void expect_same_forest(const Forest& a, const Forest& b) {
  ASSERT_EQ(a.geometry.cones.size(), b.geometry.cones.size());
  ASSERT_EQ(a.geometry.spheres.size(), b.geometry.spheres.size());
  ASSERT_EQ(a.trees.size(), b.trees.size());
  for (std::size_t k = 0; k < a.geometry.cones.size(); ++k) {
    EXPECT_EQ(a.geometry.cones[k].a, b.geometry.cones[k].a) << k;
    EXPECT_EQ(a.geometry.cones[k].b, b.geometry.cones[k].b) << k;
    EXPECT_EQ(a.geometry.cones[k].ra, b.geometry.cones[k].ra) << k;
    EXPECT_EQ(a.geometry.cones[k].rb, b.geometry.cones[k].rb) << k;
  }
  for (std::size_t k = 0; k < a.geometry.spheres.size(); ++k) {
    EXPECT_EQ(a.geometry.spheres[k].center, b.geometry.spheres[k].center) << k;
    EXPECT_EQ(a.geometry.spheres[k].radius, b.geometry.spheres[k].radius) << k;
  }
  for (std::size_t k = 0; k < a.trees.size(); ++k) {
    EXPECT_EQ(a.trees[k].index, b.trees[k].index);
    EXPECT_EQ(a.trees[k].base_xy, b.trees[k].base_xy);
    EXPECT_EQ(a.trees[k].first_cone, b.trees[k].first_cone);
    EXPECT_EQ(a.trees[k].cone_count, b.trees[k].cone_count);
  }
  EXPECT_EQ(a.geometry.ground.rough, b.geometry.ground.rough);
  EXPECT_EQ(a.geometry.ground.z0, b.geometry.ground.z0);
  EXPECT_EQ(a.geometry.ground.origin, b.geometry.ground.origin);
  EXPECT_EQ(a.geometry.ground.cell, b.geometry.ground.cell);
  EXPECT_EQ(a.geometry.ground.nx, b.geometry.ground.nx);
  EXPECT_EQ(a.geometry.ground.ny, b.geometry.ground.ny);
  EXPECT_EQ(a.geometry.ground.heights, b.geometry.ground.heights);
  EXPECT_EQ(a.mission.area_min, b.mission.area_min);
  EXPECT_EQ(a.mission.area_max, b.mission.area_max);
  EXPECT_EQ(a.mission.start, b.mission.start);
  EXPECT_EQ(a.mission.goal, b.mission.goal);
}

/// Area of the disk (centre c, radius r) inside the rectangle [lo, hi], by
/// midpoint integration of the disk's chord lengths over x.
inline double disk_rect_area(const Eigen::Vector2d& c, double r, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double x0 = std::max(c.x() - r, lo.x()), x1 = std::min(c.x() + r, hi.x());
  if (!(x1 > x0)) return 0.0;
  const int n = 200000;
  const double dx = (x1 - x0) / n;
  double area = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (i + 0.5) * dx;
    const double h = std::sqrt(std::max(r * r - (x - c.x()) * (x - c.x()), 0.0));
    area += std::max(0.0, std::min(c.y() + h, hi.y()) - std::max(c.y() - h, lo.y())) * dx;
  }
  return area;
}

/// Points on the surface of a frustum: n_around x n_along on the lateral
/// surface and n_around x n_radial on each cap.
inline std::vector<Eigen::Vector3d> cone_surface_samples(const Cone& c, int n_around, int n_along, int n_radial) {
  const Eigen::Vector3d u = (c.b - c.a).normalized();
  Eigen::Vector3d e1 = u.cross(std::abs(u.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX()).normalized();
  const Eigen::Vector3d e2 = u.cross(e1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n_around; ++i) {
    const double th = 6.283185307179586 * i / n_around;
    const Eigen::Vector3d radial = std::cos(th) * e1 + std::sin(th) * e2;
    for (int k = 0; k <= n_along; ++k) {
      const double t = static_cast<double>(k) / n_along;
      pts.push_back(c.a + t * (c.b - c.a) + (c.ra + t * (c.rb - c.ra)) * radial);
    }
    for (int k = 0; k < n_radial; ++k) {
      const double f = static_cast<double>(k) / n_radial;
      pts.push_back(c.a + f * c.ra * radial);
      pts.push_back(c.b + f * c.rb * radial);
    }
  }
  return pts;
}

}  // namespace rappids::test
