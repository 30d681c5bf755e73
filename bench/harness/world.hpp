#pragma once
// One scene, ready to fly through: the analytic forest with its ground truth
// (for the metrics) and its Embree BVH (for the camera).
#include "scenes/embree_device.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest.hpp"
#include "scenes/ground_truth.hpp"

namespace rappids {

struct World {
  GroundTruth truth;  ///< owns the Forest (truth.forest())
  EmbreeScene scene;

  World(Forest forest, const EmbreeDevice& device) : truth(std::move(forest)), scene(truth.forest(), device) {}
  const Forest& forest() const { return truth.forest(); }
};

}  // namespace rappids
