#pragma once
// What a scene is made of, apart from any mission flown in it: the exact
// solids the camera renders (EmbreeScene) and ground truth measures
// (GroundTruth). Today analytic shapes and a ground; triangle meshes are to
// join them here. A Forest (forest.hpp) is one way to make a SceneGeometry
// and a Mission; nothing that renders or measures needs more than this.
#include <vector>

#include "scenes/ground.hpp"
#include "scenes/shapes.hpp"

namespace rappids {

struct SceneGeometry {
  std::vector<Cone> cones;      ///< frustums (trunks, branches) [m, W]
  std::vector<Sphere> spheres;  ///< spheres (bushes) [m, W]
  Ground ground;                ///< flat z = 0 by default
};

}  // namespace rappids
