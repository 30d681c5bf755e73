#pragma once
// Scripted scenes the episode tests fly through.
#include "bench/harness/episode_config.hpp"
#include "bench/harness/variant.hpp"
#include "scenes/forest.hpp"

namespace rappids {

/// One vertical trunk of `radius` [m] at (trunk_x, 0) on flat ground, start
/// (0, 0, 1), goal (30, 0, 1), area [0, 40] x [-10, 10].
inline Forest single_trunk_forest(double trunk_x, double radius) {
  Forest f;
  f.mission.area_min = {0, -10};
  f.mission.area_max = {40, 10};
  f.mission.start = {0, 0, 1};
  f.mission.goal = {30, 0, 1};
  Cone c;
  c.a = {trunk_x, 0, -0.5};
  c.b = {trunk_x, 0, 10};
  c.ra = radius;
  c.rb = radius;
  f.geometry.cones.push_back(c);
  TreeInfo t;
  t.base_xy = {trunk_x, 0};
  t.first_cone = 0;
  t.cone_count = 1;
  f.trees.push_back(t);
  return f;
}

/// The paper variant's episode at width x height pixels (the default
/// intrinsics resized), 300 candidates per frame and a time limit [s].
inline EpisodeConfig paper_test_config(int width, int height, double time_limit_s) {
  EpisodeConfig c;
  c.camera.intrinsics = PinholeIntrinsics{}.resized(width, height);
  c.planner.budget.max_candidates = 300;
  c.settings.time_limit_s = time_limit_s;
  return paper_variant().apply(c);
}

}  // namespace rappids
