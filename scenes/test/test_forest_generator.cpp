// generate_forest: Poisson statistics, clearings, documented geometry,
// determinism (seeds, threads, tree independence).
#include <omp.h>

#include <cmath>
#include <map>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "scenes/forest_generator.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/test/forest_test_util.hpp"

namespace rappids {
namespace {

constexpr int kSeeds = 400;

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double variance(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return s / static_cast<double>(v.size() - 1);
}

// Vertical trunks of one fixed radius, no branches: a candidate is rejected
// exactly when its base is within clearing_radius + radius of start or goal.
TEST(ForestGenerator, PoissonCountMatchesAreaOutsideClearings) {
  ForestSpec spec;
  spec.density = 0.2;
  spec.max_lean = 0.0;
  spec.branch_count = {0, 0};
  spec.taper = {1.0, 1.0};
  spec.trunk_radius = {0.2, 0.2};
  const Eigen::Vector2d lo(0.0, -0.5 * spec.width), hi(spec.length, 0.5 * spec.width);
  const double r_ex = spec.clearing_radius + 0.2;
  const double area = spec.length * spec.width - test::disk_rect_area({0.0, 0.0}, r_ex, lo, hi) -
                      test::disk_rect_area({spec.goal_distance, 0.0}, r_ex, lo, hi);
  const double expected = spec.density * area;
  std::vector<double> counts, strip_a, strip_b;
  for (int s = 0; s < kSeeds; ++s) {
    const Forest f = generate_forest(spec, static_cast<std::uint64_t>(s));
    counts.push_back(static_cast<double>(f.trees.size()));
    double a = 0, b = 0;
    for (const auto& t : f.trees) {
      EXPECT_GE((t.base_xy - Eigen::Vector2d(0, 0)).norm(), r_ex);
      EXPECT_GE((t.base_xy - Eigen::Vector2d(spec.goal_distance, 0)).norm(), r_ex);
      if (t.base_xy.x() >= 10.0 && t.base_xy.x() < 20.0) ++a;
      if (t.base_xy.x() >= 34.0) ++b;
    }
    strip_a.push_back(a);
    strip_b.push_back(b);
  }
  const double se = std::sqrt(expected / kSeeds);  // Poisson: variance = mean
  EXPECT_NEAR(mean(counts), expected, 3.0 * se);
  // Dispersion of a Poisson count: variance / mean = 1 (sd of the ratio ~ sqrt(2/n) = 0.07).
  EXPECT_NEAR(variance(counts) / mean(counts), 1.0, 0.25);
  // Uniform positions: strips away from the clearings hold rho * strip area.
  const double ea = spec.density * 10.0 * spec.width, eb = spec.density * 6.0 * spec.width;
  EXPECT_NEAR(mean(strip_a), ea, 3.0 * std::sqrt(ea / kSeeds));
  EXPECT_NEAR(mean(strip_b), eb, 3.0 * std::sqrt(eb / kSeeds));
}

// Default trees (leaning, branches): rejection depends on the shape, but a
// base more than 10 m from both clearing centres is never rejected.
TEST(ForestGenerator, PoissonCountFarFromClearingsWithDefaultTrees) {
  ForestSpec spec;
  spec.density = 0.1;
  const Eigen::Vector2d lo(0.0, -0.5 * spec.width), hi(spec.length, 0.5 * spec.width);
  const double far = spec.clearing_radius + 10.0;
  // The two 12 m disks overlap inside the area only if 30 < 24: they don't.
  const double area = spec.length * spec.width - test::disk_rect_area({0.0, 0.0}, far, lo, hi) -
                      test::disk_rect_area({spec.goal_distance, 0.0}, far, lo, hi);
  const double expected = spec.density * area;
  std::vector<double> counts, totals;
  for (int s = 0; s < kSeeds; ++s) {
    const Forest f = generate_forest(spec, 1000u + static_cast<std::uint64_t>(s));
    double n = 0;
    for (const auto& t : f.trees)
      if ((t.base_xy - Eigen::Vector2d(0, 0)).norm() >= far && (t.base_xy - Eigen::Vector2d(spec.goal_distance, 0)).norm() >= far) ++n;
    counts.push_back(n);
    totals.push_back(static_cast<double>(f.trees.size()));
  }
  EXPECT_NEAR(mean(counts), expected, 3.0 * std::sqrt(expected / kSeeds));
  // Overall: fewer than rho * area (clearings), more than rho * (area minus the bare clearings).
  EXPECT_LT(mean(totals), spec.density * spec.length * spec.width);
  EXPECT_GT(mean(totals), expected);
}

// No shape enters a clearing cylinder: checked two ways on default forests
// with rough ground: (1) dense points on every cone surface keep their xy
// distance from the clearing centre >= radius; (2) tracing the clearing's
// vertical axis with the exact clearance_to_trees never comes closer than
// the radius (1 mm tolerance).
TEST(ForestGenerator, NoShapeInsideClearings) {
  ForestSpec spec;
  spec.density = 0.3;
  spec.rough_ground = true;
  spec.bush_density = 0.1;
  for (int s = 0; s < 30; ++s) {
    const Forest f = generate_forest(spec, 77u + static_cast<std::uint64_t>(s));
    const GroundTruth gt(f.geometry);
    for (const Eigen::Vector2d& centre : {Eigen::Vector2d(0, 0), Eigen::Vector2d(spec.goal_distance, 0)}) {
      for (const auto& c : f.geometry.cones)
        for (const auto& p : test::cone_surface_samples(c, 24, 20, 4))
          ASSERT_GE((p.head<2>() - centre).norm(), spec.clearing_radius) << "seed " << s;
      for (const auto& b : f.geometry.spheres)
        ASSERT_GE((b.center.head<2>() - centre).norm(), spec.clearing_radius + b.radius);
      double z = -2.0;
      while (z < 20.0) {
        const double d = gt.clearance_to_trees({centre.x(), centre.y(), z});
        ASSERT_GE(d, spec.clearing_radius - 1e-3) << "seed " << s << " z " << z;
        z += std::max(d - spec.clearing_radius, 1e-3);
      }
    }
    // Start and goal are as documented, and free.
    EXPECT_DOUBLE_EQ(f.mission.start.z(), f.geometry.ground.height(0, 0) + spec.flight_height);
    EXPECT_DOUBLE_EQ(f.mission.goal.z(), f.geometry.ground.height(spec.goal_distance, 0) + spec.flight_height);
    EXPECT_GE(gt.clearance_to_trees(f.mission.start), spec.clearing_radius);
  }
}

// Every tree is as documented by the spec.
TEST(ForestGenerator, TreesFollowTheSpec) {
  ForestSpec spec;
  spec.density = 0.3;
  spec.rough_ground = true;
  std::size_t branches = 0;
  for (int s = 0; s < 20; ++s) {
    const Forest f = generate_forest(spec, static_cast<std::uint64_t>(s));
    ASSERT_FALSE(f.trees.empty());
    std::uint32_t next = 0;
    for (std::size_t t = 0; t < f.trees.size(); ++t) {
      const TreeInfo& info = f.trees[t];
      if (t > 0) {
        EXPECT_GT(info.index, f.trees[t - 1].index);
      }
      EXPECT_EQ(info.first_cone, next);
      next += info.cone_count;
      ASSERT_LE(next, f.geometry.cones.size());
      EXPECT_GE(info.cone_count, 1u + spec.branch_count.min);
      EXPECT_LE(info.cone_count, 1u + spec.branch_count.max);
      EXPECT_GE(info.base_xy.x(), 0.0);
      EXPECT_LE(info.base_xy.x(), spec.length);
      EXPECT_LE(std::abs(info.base_xy.y()), 0.5 * spec.width);
      // Trunk: axis through the ground point at the base, lean and sizes in range.
      const Cone& trunk = f.geometry.cones[info.first_cone];
      const Eigen::Vector3d ground_pt(info.base_xy.x(), info.base_xy.y(), f.geometry.ground.height(info.base_xy.x(), info.base_xy.y()));
      const Eigen::Vector3d d = (trunk.b - trunk.a).normalized();
      EXPECT_NEAR(((ground_pt - trunk.a) - (ground_pt - trunk.a).dot(d) * d).norm(), 0.0, 1e-9);
      EXPECT_NEAR((ground_pt - trunk.a).norm(), spec.trunk_sink, 1e-9);
      const double height = (trunk.b - ground_pt).norm();
      EXPECT_GE(height, spec.trunk_height.min - 1e-9);
      EXPECT_LE(height, spec.trunk_height.max + 1e-9);
      EXPECT_LE(std::acos(std::min(d.z(), 1.0)), spec.max_lean + 1e-9);
      const double r0 = trunk.ra + (trunk.rb - trunk.ra) * spec.trunk_sink / (spec.trunk_sink + height);
      EXPECT_GE(r0, spec.trunk_radius.min - 1e-9);
      EXPECT_LE(r0, spec.trunk_radius.max + 1e-9);
      EXPECT_GE(trunk.rb / r0, spec.taper.min - 1e-9);
      EXPECT_LE(trunk.rb / r0, spec.taper.max + 1e-9);
      // Branches: root on the trunk axis inside the trunk, length and angles in range.
      const PreparedCone pt(trunk);
      for (std::uint32_t k = 1; k < info.cone_count; ++k) {
        const Cone& br = f.geometry.cones[info.first_cone + k];
        ++branches;
        EXPECT_EQ(cone_distance(pt, br.a), 0.0);
        const double h = (br.a - ground_pt).dot(d);
        EXPECT_NEAR(((br.a - ground_pt) - h * d).norm(), 0.0, 1e-9);
        EXPECT_GE(h, std::min(spec.branch_height.min, 0.9 * height) - 1e-9);
        EXPECT_LE(h, spec.branch_height.max + 1e-9);
        const double r_trunk = r0 + (trunk.rb - r0) * h / height;
        const double len = (br.b - br.a).norm() - r_trunk;
        EXPECT_GE(len, spec.branch_length.min - 1e-9);
        EXPECT_LE(len, spec.branch_length.max + 1e-9);
        const double elev = std::asin((br.b - br.a).normalized().z());
        EXPECT_GE(elev, spec.branch_elevation.min - 1e-9);
        EXPECT_LE(elev, spec.branch_elevation.max + 1e-9);
        EXPECT_LE(br.ra, std::min(spec.branch_radius.max, 0.9 * r_trunk) + 1e-12);
        EXPECT_LE(br.rb, br.ra * spec.branch_taper.max + 1e-12);
        EXPECT_GE(br.rb, br.ra * spec.branch_taper.min - 1e-12);
      }
    }
    EXPECT_EQ(next, f.geometry.cones.size());
  }
  // Mean branch count (0..6 uniform): 3 per tree, so thousands here.
  EXPECT_GT(branches, 1000u);
}

TEST(ForestGenerator, RoughGroundHasTheRequestedRoughness) {
  ForestSpec spec;
  spec.rough_ground = true;
  spec.ground_roughness = 0.15;
  double sum_rms = 0.0;
  const int n = 20;
  for (int s = 0; s < n; ++s) {
    const Ground g = generate_forest(spec, static_cast<std::uint64_t>(s)).geometry.ground;
    ASSERT_TRUE(g.rough);
    EXPECT_EQ(g.cell, spec.ground_cell);
    // The grid covers the area plus the margin.
    EXPECT_LE(g.origin.x(), -spec.ground_margin + 1e-12);
    EXPECT_LE(g.origin.y(), -0.5 * spec.width - spec.ground_margin + 1e-12);
    EXPECT_GE(g.origin.x() + g.cell * (g.nx - 1), spec.length + spec.ground_margin - 1e-9);
    EXPECT_GE(g.origin.y() + g.cell * (g.ny - 1), 0.5 * spec.width + spec.ground_margin - 1e-9);
    double ss = 0.0;
    for (double h : g.heights) ss += h * h;
    sum_rms += std::sqrt(ss / static_cast<double>(g.heights.size()));
    // Ground::height interpolates the vertices exactly at the vertices.
    EXPECT_DOUBLE_EQ(g.height(g.origin.x() + 3 * g.cell, g.origin.y() + 5 * g.cell), g.vertex_height(3, 5));
  }
  EXPECT_NEAR(sum_rms / n, spec.ground_roughness, 0.15 * spec.ground_roughness);
  const Ground flat = generate_forest(ForestSpec{}, 1).geometry.ground;
  EXPECT_FALSE(flat.rough);
  EXPECT_EQ(flat.z0, 0.0);
}

TEST(ForestGenerator, BushesArePoissonAndOnTheGround) {
  ForestSpec spec;
  spec.bush_density = 0.05;
  spec.rough_ground = true;
  const Eigen::Vector2d lo(0.0, -0.5 * spec.width), hi(spec.length, 0.5 * spec.width);
  std::vector<double> counts;
  for (int s = 0; s < 200; ++s) {
    const Forest f = generate_forest(spec, static_cast<std::uint64_t>(s));
    double far = 0;
    for (const auto& b : f.geometry.spheres) {
      EXPECT_GE(b.radius, spec.bush_radius.min);
      EXPECT_LE(b.radius, spec.bush_radius.max);
      EXPECT_DOUBLE_EQ(b.center.z(), f.geometry.ground.height(b.center.x(), b.center.y()) + spec.bush_lift * b.radius);
      const Eigen::Vector2d xy = b.center.head<2>();
      if ((xy - Eigen::Vector2d(0, 0)).norm() >= 3.0 && (xy - Eigen::Vector2d(spec.goal_distance, 0)).norm() >= 3.0) ++far;
    }
    counts.push_back(far);
  }
  const double area = spec.length * spec.width - test::disk_rect_area({0, 0}, 3.0, lo, hi) -
                      test::disk_rect_area({spec.goal_distance, 0}, 3.0, lo, hi);
  const double expected = spec.bush_density * area;
  EXPECT_NEAR(mean(counts), expected, 3.0 * std::sqrt(expected / 200.0));
  EXPECT_TRUE(generate_forest(ForestSpec{}, 3).geometry.spheres.empty());  // off by default
}

TEST(ForestGenerator, SameSeedSameForestDifferentSeedDifferent) {
  ForestSpec spec;
  spec.rough_ground = true;
  spec.bush_density = 0.05;
  const Forest a = generate_forest(spec, 42), b = generate_forest(spec, 42), c = generate_forest(spec, 43);
  test::expect_same_forest(a, b);
  ASSERT_FALSE(a.geometry.cones.empty());
  ASSERT_FALSE(c.geometry.cones.empty());
  EXPECT_NE(a.geometry.cones[0].a, c.geometry.cones[0].a);
  EXPECT_NE(a.geometry.ground.heights, c.geometry.ground.heights);
  ASSERT_FALSE(a.geometry.spheres.empty());
  ASSERT_FALSE(c.geometry.spheres.empty());
  EXPECT_NE(a.geometry.spheres[0].center, c.geometry.spheres[0].center);
}

TEST(ForestGenerator, IndependentOfThreads) {
  ForestSpec spec;
  spec.density = 0.2;
  spec.rough_ground = true;
  spec.bush_density = 0.05;
  const int n = 8;
  std::vector<Forest> serial, parallel(n);
  for (int s = 0; s < n; ++s) serial.push_back(generate_forest(spec, static_cast<std::uint64_t>(s)));
  int threads_seen = 0;
#pragma omp parallel for num_threads(2) schedule(static, 1) reduction(max : threads_seen)
  for (int s = 0; s < n; ++s) {
    parallel[s] = generate_forest(spec, static_cast<std::uint64_t>(s));
    threads_seen = std::max(threads_seen, omp_get_num_threads());
  }
  EXPECT_EQ(threads_seen, 2);
  for (int s = 0; s < n; ++s) test::expect_same_forest(serial[s], parallel[s]);
}

// Tree k depends only on (seed, k): a denser forest of the same seed holds
// every tree of the sparser one, identical.
TEST(ForestGenerator, TreeShapeIndependentOfOtherTrees) {
  ForestSpec sparse, dense;
  sparse.density = 0.05;
  dense.density = 0.3;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Forest a = generate_forest(sparse, seed), b = generate_forest(dense, seed);
    ASSERT_GT(b.trees.size(), a.trees.size());
    std::map<std::uint32_t, const TreeInfo*> by_index;
    for (const auto& t : b.trees) by_index[t.index] = &t;
    for (const auto& t : a.trees) {
      const auto it = by_index.find(t.index);
      ASSERT_NE(it, by_index.end()) << "tree " << t.index;
      const TreeInfo& u = *it->second;
      EXPECT_EQ(t.base_xy, u.base_xy);
      ASSERT_EQ(t.cone_count, u.cone_count);
      for (std::uint32_t k = 0; k < t.cone_count; ++k) {
        EXPECT_EQ(a.geometry.cones[t.first_cone + k].a, b.geometry.cones[u.first_cone + k].a);
        EXPECT_EQ(a.geometry.cones[t.first_cone + k].b, b.geometry.cones[u.first_cone + k].b);
        EXPECT_EQ(a.geometry.cones[t.first_cone + k].ra, b.geometry.cones[u.first_cone + k].ra);
      }
    }
  }
}

TEST(ForestGenerator, InvalidSpecThrows) {
  ForestSpec spec;
  spec.density = -1.0;
  EXPECT_THROW(generate_forest(spec, 1), std::invalid_argument);
}

}  // namespace
}  // namespace rappids
