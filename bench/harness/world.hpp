#pragma once
// One scene, ready to fly through: its geometry as exact ground truth (for
// the metrics) and as an Embree BVH (for the camera), and the mission flown
// in it (start, goal, flight envelope).
#include "scenes/embree_device.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/mission.hpp"
#include "scenes/scene_geometry.hpp"

namespace rappids {

struct World {
  GroundTruth truth;  ///< owns the geometry (truth.geometry())
  EmbreeScene scene;
  Mission mission;

  /// Throws std::invalid_argument for an invalid mission or geometry.
  World(SceneGeometry geometry, Mission mission_in, const EmbreeDevice& device)
      : truth((mission_in.validate(), std::move(geometry))), scene(truth.geometry(), device),
        mission(std::move(mission_in)) {}
  /// A forest's geometry and mission.
  World(Forest forest, const EmbreeDevice& device)
      : World(std::move(forest.geometry), std::move(forest.mission), device) {}
  const SceneGeometry& geometry() const { return truth.geometry(); }
};

}  // namespace rappids
