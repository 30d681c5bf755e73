#pragma once
// What is flown in a scene: where the vehicle starts, where it must go, and
// the envelope it must stay in. Kept apart from the geometry (a mesh scene
// brings its own); a Forest makes one from its spec (forest_generator.hpp).
#include <Eigen/Core>

#include "scenes/ground.hpp"

namespace rappids {

struct Mission {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();     ///< start position, hovering [m, W]
  Eigen::Vector3d goal = Eigen::Vector3d::UnitX();     ///< goal position [m, W]
  Eigen::Vector2d area_min = Eigen::Vector2d::Zero();  ///< (x, y) extent of the flight area [m, W]
  Eigen::Vector2d area_max = Eigen::Vector2d::Ones();
  /// The surface altitudes are measured from (the envelope's floor and
  /// ceiling follow it); for a forest, the scene's own ground.
  Ground ground;

  /// Throws std::invalid_argument naming the field: start, goal and the
  /// area finite, area_min < area_max on both axes.
  void validate() const;
};

}  // namespace rappids
