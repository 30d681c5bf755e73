// Scene difficulty metrics on analytic scenes: empty, one tree on the path,
// a corridor between two walls, a wall of trees with one gap of known width,
// the detour around a big trunk; determinism on a generated forest.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "metrics/difficulty/flight_slice.hpp"
#include "metrics/difficulty/ray_fans.hpp"
#include "metrics/difficulty/scene_difficulty.hpp"
#include "scenes/forest_generator.hpp"

namespace rappids {
namespace {

// The paper suite's mission: 30 m along +x at 1 m over flat ground, area 40 x 20 m.
Mission level_mission() {
  Mission m;
  m.start = {0.0, 0.0, 1.0};
  m.goal = {30.0, 0.0, 1.0};
  m.area_min = {0.0, -10.0};
  m.area_max = {40.0, 10.0};
  return m;
}

Cone trunk(double x, double y, double radius) {
  Cone c;
  c.a = {x, y, -0.5};
  c.b = {x, y, 12.0};
  c.ra = c.rb = radius;
  return c;
}

// A horizontal cylinder along x at lateral position y (a wall beside the path).
Cone tube_along_x(double y, double radius) {
  Cone c;
  c.a = {-20.0, y, 1.0};
  c.b = {60.0, y, 1.0};
  c.ra = c.rb = radius;
  return c;
}

// A tube along y across the path at x (a wall in front).
Cone tube_along_y(double x, double radius) {
  Cone c;
  c.a = {x, -20.0, 1.0};
  c.b = {x, 20.0, 1.0};
  c.ra = c.rb = radius;
  return c;
}

// Trees of radius 0.2 every 0.3 m along x = 15 (an unbroken wall) but for one
// gap of surface-to-surface width w centred at y = 2.
SceneGeometry wall_with_gap(double w) {
  SceneGeometry g;
  const double r = 0.2;
  for (double y = 2.0 - w / 2 - r; y > -12.0; y -= 0.3) g.cones.push_back(trunk(15.0, y, r));
  for (double y = 2.0 + w / 2 + r; y < 12.0; y += 0.3) g.cones.push_back(trunk(15.0, y, r));
  return g;
}

TEST(SceneDifficulty, EmptySceneHasNothingInTheWay) {
  const GroundTruth truth{SceneGeometry{}};
  const DifficultyConfig cfg;
  const SceneDifficulty d = scene_difficulty(truth, level_mission(), cfg);
  EXPECT_EQ(d.straight_min_clearance, cfg.range);
  EXPECT_EQ(d.straight_mean_clearance, cfg.range);
  EXPECT_EQ(d.visibility, cfg.range);
  EXPECT_EQ(d.dispersion, 0.0);
  EXPECT_EQ(d.characteristic_dimension, 2 * cfg.range);
  ASSERT_TRUE(d.path_found);
  EXPECT_DOUBLE_EQ(d.shortest_path_m, 30.0);
  EXPECT_DOUBLE_EQ(d.tortuosity, 1.0);
  EXPECT_EQ(d.traversability, cfg.range);
  EXPECT_DOUBLE_EQ(d.relative_gap, 2 * cfg.range / (2 * cfg.physical_radius));
  EXPECT_DOUBLE_EQ(d.mean_relative_gap, 2 * cfg.range / (2 * cfg.physical_radius));
  EXPECT_EQ(d.blocked_area_fraction, 0.0);
  EXPECT_EQ(d.view_free_share, 1.0);
  EXPECT_EQ(d.view_blocked_fraction, 0.0);
  EXPECT_EQ(d.view_best_depth, cfg.view.range);
  EXPECT_EQ(d.path_samples, 61);  // every 0.5 m over 30 m
}

TEST(SceneDifficulty, OneTreeOnThePath) {
  SceneGeometry g;
  g.cones.push_back(trunk(15.0, 0.0, 0.25));
  const GroundTruth truth{g};
  const DifficultyConfig cfg;
  const SceneDifficulty d = scene_difficulty(truth, level_mission(), cfg);
  EXPECT_EQ(d.straight_min_clearance, 0.0);  // the straight line runs through the trunk
  // Mean distance to the trunk over the segment: 2 * integral_0^15 min(cap, max(0, |x| - R)) / 30.
  const double R = 0.25, cap = cfg.range;
  const double exact = 2.0 * ((cap - R) * (cap - R) / 2 + cap * (15.0 - cap)) / 30.0;
  EXPECT_NEAR(d.straight_mean_clearance, exact, 1e-3);
  // The detour around the trunk inflated by the physical radius: tangent, arc, tangent.
  const double rho = R + cfg.physical_radius, dist = 15.0;
  const double L = 2 * std::sqrt(dist * dist - rho * rho) + rho * (std::numbers::pi - 2 * std::acos(rho / dist));
  ASSERT_TRUE(d.path_found);
  EXPECT_GE(d.shortest_path_m, L - 1e-3);  // certified free: never shorter than the true shortest
  EXPECT_LE(d.shortest_path_m, L + 0.02);
  EXPECT_GT(d.tortuosity, 1.0);
  EXPECT_LT(d.visibility, cap);
  EXPECT_GT(d.dispersion, 0.0);
  EXPECT_LT(d.view_free_share, 1.0);  // the trunk fills some of the view on the way
  EXPECT_EQ(d.view_blocked_fraction, 0.0);
}

TEST(SceneDifficulty, BigTrunkDetourHasTheAnalyticTortuosity) {
  SceneGeometry g;
  g.cones.push_back(trunk(15.0, 0.0, 3.0));
  const GroundTruth truth{g};
  const DifficultyConfig cfg;
  const SceneDifficulty d = scene_difficulty(truth, level_mission(), cfg);
  const double rho = 3.0 + cfg.physical_radius, dist = 15.0;
  const double L = 2 * std::sqrt(dist * dist - rho * rho) + rho * (std::numbers::pi - 2 * std::acos(rho / dist));
  ASSERT_TRUE(d.path_found);
  EXPECT_GE(d.shortest_path_m, L - 1e-3);
  EXPECT_LE(d.shortest_path_m, L + 0.03);
  EXPECT_NEAR(d.tortuosity, L / 30.0, 0.001);  // 1.0243
}

TEST(SceneDifficulty, CorridorBetweenTwoWalls) {
  // Walls 1 m to either side of the path along its whole length: corridor width W = 2 m.
  SceneGeometry g;
  g.cones.push_back(tube_along_x(6.0, 5.0));
  g.cones.push_back(tube_along_x(-6.0, 5.0));
  const GroundTruth truth{g};
  const DifficultyConfig cfg;
  const SceneDifficulty d = scene_difficulty(truth, level_mission(), cfg);
  EXPECT_NEAR(d.straight_min_clearance, 1.0, 1e-9);
  EXPECT_NEAR(d.straight_mean_clearance, 1.0, 1e-9);
  ASSERT_TRUE(d.path_found);
  EXPECT_DOUBLE_EQ(d.tortuosity, 1.0);
  // Ray k at angle phi = 2 pi k / 16 in the slice reaches the wall after 1 / |sin phi| m.
  double vis = 0.0;
  int hits = 0;
  for (int k = 0; k < 16; ++k) {
    const double s = std::abs(std::sin(2 * std::numbers::pi * k / 16));
    const double len = s > 0.1 ? std::min(cfg.range, 1.0 / s) : cfg.range;
    vis += len / 16;
    hits += len < cfg.dispersion_range ? 1 : 0;
  }
  EXPECT_EQ(hits, 14);  // all but the two along the corridor
  EXPECT_NEAR(d.visibility, vis, 2e-3);
  EXPECT_EQ(d.dispersion, 4.0);  // two arcs of hits
  EXPECT_NEAR(d.characteristic_dimension, 2.0, 2e-3);
  EXPECT_NEAR(d.mean_relative_gap, 2.0 / 0.6, 1e-2);
  // Free cells: |y| <= 0.7, obstacle distance 1 - |y|: mean 0.65 (to the grid's resolution).
  EXPECT_NEAR(d.traversability, 0.65, 0.01);
  // The widest passage is the corridor itself: 2 m wide (the grid's cells lie 5 cm off its axis).
  EXPECT_LE(d.relative_gap, 2.0 / 0.6 + 1e-9);
  EXPECT_GE(d.relative_gap, 1.9 / 0.6 - 1e-9);
  // Free share of the area: |y| <= 0.7 of |y| <= 10.
  EXPECT_NEAR(d.blocked_area_fraction, 1.0 - 1.4 / 20.0, 0.006);
}

class WallWithGap : public ::testing::TestWithParam<double> {};

TEST_P(WallWithGap, GapAndPathFollowTheGapWidth) {
  const double w = GetParam();
  const GroundTruth truth{wall_with_gap(w)};
  DifficultyConfig cfg;
  const SceneDifficulty d = scene_difficulty(truth, level_mission(), cfg);
  const double diameter = 2 * cfg.physical_radius;
  // The widest passage is the gap: width w, to the grid's resolution (cells 5 cm off its centre).
  EXPECT_LE(d.relative_gap, w / diameter + 1e-9);
  EXPECT_GE(d.relative_gap, (w - 0.2) / diameter);
  EXPECT_EQ(d.straight_min_clearance, 0.0);
  if (w > diameter + 0.2) {
    ASSERT_TRUE(d.path_found);
    // Through the gap, over the top of the lower edge tree inflated by the
    // physical radius: it crosses x = 15 at y >= 2 - w/2 + r_phys, and the
    // two straight legs through that point are free.
    const double y = 2.0 - w / 2 + cfg.physical_radius;
    const double L = 2 * std::hypot(15.0, y);
    EXPECT_GE(d.shortest_path_m, L - 1e-3);
    EXPECT_LE(d.shortest_path_m, L + 0.03);
  } else if (w < diameter) {
    EXPECT_FALSE(d.path_found);  // the vehicle does not fit
    EXPECT_TRUE(std::isnan(d.tortuosity));
  }
}

INSTANTIATE_TEST_SUITE_P(Widths, WallWithGap, ::testing::Values(0.4, 0.5, 1.0, 1.6));

TEST(RayFans, DispersionAndCharacteristicDimensionOfOneTree) {
  SceneGeometry g;
  g.cones.push_back(trunk(2.0, 0.0, 0.2));
  const GroundTruth truth{g};
  const auto fan = ray_fan(truth, {0.0, 0.0, 1.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 16, 10.0);
  ASSERT_EQ(fan.size(), 16u);
  EXPECT_NEAR(fan[0], 1.8, 1e-3);  // the ray at the trunk stops at its surface
  for (std::size_t k = 1; k < 16; ++k) EXPECT_EQ(fan[k], 10.0) << k;  // 22.5 deg passes 0.77 m from its axis
  EXPECT_EQ(dispersion(fan, 3.0), 2);
  EXPECT_EQ(dispersion(fan, 1.0), 0);
  EXPECT_NEAR(characteristic_dimension(fan), 11.8, 1e-3);
  EXPECT_EQ(dispersion({1, 1, 5, 5, 1, 5}, 3.0), 4);
  EXPECT_EQ(dispersion({1, 1, 1}, 3.0), 0);
  EXPECT_THROW(characteristic_dimension({1, 2, 3}), std::invalid_argument);
}

TEST(RayFans, ForwardViewOfAWallIsBlocked) {
  SceneGeometry g;
  g.cones.push_back(tube_along_y(7.5, 5.0));  // its face at x = 2.5
  const GroundTruth truth{g};
  ForwardViewSpec spec;
  const ForwardView v = forward_view(truth, {0.0, 0.0, 1.0}, Eigen::Vector3d::UnitX(), spec);
  EXPECT_EQ(v.free_share, 0.0);
  // The sphere's centre stops 0.6 m before the face, i.e. at x = 1.9, along every direction.
  EXPECT_GE(v.best_depth, 1.9 - 1e-3);
  EXPECT_LT(v.best_depth, 2.5);
  const ForwardView open = forward_view(truth, {0.0, 0.0, 1.0}, -Eigen::Vector3d::UnitX(), spec);
  EXPECT_EQ(open.free_share, 1.0);
  EXPECT_EQ(open.best_depth, spec.range);
  spec.depth = 0.5;  // not beyond near
  EXPECT_THROW(forward_view(truth, {0, 0, 1}, Eigen::Vector3d::UnitX(), spec), std::invalid_argument);
}

TEST(SceneDifficulty, DeterministicOnAGeneratedForest) {
  ForestSpec spec;
  spec.density = 0.2;
  const Forest f = generate_forest(spec, 7);
  const DifficultyConfig cfg;
  const GroundTruth a{f.geometry}, b{f.geometry};
  const std::string first = difficulty_json(scene_difficulty(a, f.mission, cfg)).dump();
  EXPECT_EQ(first, difficulty_json(scene_difficulty(a, f.mission, cfg)).dump());
  EXPECT_EQ(first, difficulty_json(scene_difficulty(b, f.mission, cfg)).dump());
  // Every metric is present and finite (a path exists in this forest, or tortuosity is null).
  const auto j = difficulty_json(scene_difficulty(a, f.mission, cfg));
  for (const auto& m : difficulty_metrics()) {
    ASSERT_TRUE(j.contains(m.name)) << m.name;
    if (std::string(m.name) != "tortuosity") {
      EXPECT_TRUE(j[m.name].is_number()) << m.name;
    }
  }
}

TEST(SceneDifficulty, ConfigValidationNamesTheField) {
  DifficultyConfig cfg;
  cfg.rays = 7;
  try {
    cfg.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DifficultyConfig.rays"), std::string::npos) << e.what();
  }
  cfg = DifficultyConfig{};
  cfg.grid_cell = 0.0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rappids

namespace rappids {
namespace {

TEST(GreedyWalk, ReachesTheGoalInAnEmptySceneAndAroundOneTree) {
  const GroundTruth empty{SceneGeometry{}};
  const GreedyWalkSpec spec;
  const GreedyWalk w = greedy_walk(empty, {0, 0, 1}, {30, 0, 1}, spec);
  EXPECT_TRUE(w.reached);
  EXPECT_EQ(w.progress, 1.0);
  EXPECT_EQ(w.steps, 58);  // 0.5 m steps straight at the goal until within 1 m of it
  SceneGeometry g;
  g.cones.push_back(trunk(15.0, 0.0, 0.25));
  const GroundTruth one{g};
  EXPECT_TRUE(greedy_walk(one, {0, 0, 1}, {30, 0, 1}, spec).reached);
}

TEST(GreedyWalk, StopsBeforeAWallAcrossTheWay) {
  SceneGeometry g;
  g.cones.push_back(tube_along_y(20.0, 5.0));  // face at x = 15, across the whole area
  const GroundTruth truth{g};
  const GreedyWalkSpec spec;
  const GreedyWalk w = greedy_walk(truth, {0, 0, 1}, {30, 0, 1}, spec);
  EXPECT_FALSE(w.reached);
  // It stops once no direction is free to 1.5 m: the planning sphere (0.6 m)
  // must fit short of the face, so it ends between 15 - 1.5 - 0.6 - step and 15 - 0.3.
  EXPECT_GT(w.progress, (15.0 - 2.1 - 0.5) / 30.0);
  EXPECT_LT(w.progress, (15.0 - 0.3) / 30.0);
  const SceneDifficulty d = scene_difficulty(truth, level_mission(), DifficultyConfig{});
  EXPECT_EQ(d.greedy_reach_share, 0.0);
  EXPECT_LT(d.greedy_progress, 0.5);
  EXPECT_EQ(d.greedy_min_share, 0.0);  // every walk ends stuck
  EXPECT_FALSE(d.path_found);
}

TEST(GreedyWalk, EmptySceneMetricsAreOne) {
  const GroundTruth truth{SceneGeometry{}};
  const SceneDifficulty d = scene_difficulty(truth, level_mission(), DifficultyConfig{});
  EXPECT_EQ(d.greedy_progress, 1.0);
  EXPECT_EQ(d.greedy_reach_share, 1.0);
  EXPECT_EQ(d.greedy_min_share, 1.0);
}

}  // namespace
}  // namespace rappids
