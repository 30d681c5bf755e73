#pragma once
// The analytic shapes a forest is made of. They are the ground truth: the
// renderer intersects exactly these shapes and the clearance queries measure
// distances to exactly these shapes. All lengths in metres, world frame W.
#include <Eigen/Core>

namespace rappids {

/// A truncated cone (frustum) with flat caps: axis from `a` to `b`, radius
/// `ra` at `a` and `rb` at `b`. Trunks (tapered, possibly leaning) and
/// branches are Cones. Requires |b - a| > 0, ra > 0, rb > 0.
struct Cone {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::UnitZ();
  double ra = 0.1;
  double rb = 0.1;
};

/// A sphere (bushes).
struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.5;
};

}  // namespace rappids
