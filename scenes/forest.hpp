#pragma once
// A generated forest: the analytic shapes of one scene and the mission flown
// through it. Produced by generate_forest(spec, seed) (forest_generator.hpp);
// its geometry goes to the Embree scene (rendering) and the ground truth
// (clearance, collision), its mission to the episode.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "scenes/mission.hpp"
#include "scenes/scene_geometry.hpp"

namespace rappids {

/// One tree's shapes, as an index range into SceneGeometry::cones.
struct TreeInfo {
  std::uint32_t index = 0;        ///< tree index within the scene (its generator seed)
  Eigen::Vector2d base_xy = Eigen::Vector2d::Zero();  ///< trunk base (x, y) [m]
  std::uint32_t first_cone = 0;   ///< the trunk; branches follow it
  std::uint32_t cone_count = 0;   ///< 1 + number of branches
};

/// A generated forest: its geometry, the mission flown through it (along
/// +x from start to goal) and which shapes make up which tree.
struct Forest {
  SceneGeometry geometry;
  Mission mission;
  std::vector<TreeInfo> trees;
};

}  // namespace rappids
