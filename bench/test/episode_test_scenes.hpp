#pragma once
// Scripted scenes the episode tests fly through.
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

}  // namespace rappids
