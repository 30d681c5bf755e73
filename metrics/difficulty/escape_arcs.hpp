#pragma once
// Survivability-like escapes (issue 15 part 3): from a point on the route,
// how many short, dynamically feasible ways out stay clear. The escapes are
// horizontal constant-curvature arcs (straight lines among them) of a fixed
// length, starting at the point with headings spread over the central part
// of the camera's horizontal field of view around the heading to the goal
// (where a memoryless depth-image planner can put its next trajectory) and
// curvatures in [-max_curvature, max_curvature] (a turn radius the vehicle
// flies at speed). An arc is clear if a sphere of `radius` swept along its
// whole length touches no obstacle (the solids other than the ground, as
// every difficulty metric; sphere tracing on the exact clearance to 1 mm).
#include <Eigen/Core>

#include "scenes/ground_truth.hpp"

namespace rappids {

struct EscapeArcSpec {
  double tan_half_h = 160.0 / 193.0;  ///< camera: the horizontal half field of view's tangent
  double margin = 0.1;                ///< headings span the central (1 - 2 margin) of the image width
  int headings = 7;                   ///< >= 1 (one: straight at the goal)
  int curvatures = 5;                 ///< >= 1, odd: from -max_curvature to +max_curvature, 0 among them
  double max_curvature = 0.5;         ///< [1/m] (turn radius 2 m: 3 m/s at 4.5 m/s^2 lateral)
  double length = 4.0;                ///< arc length [m] (about 1.5 s at the paper's speeds)
  double radius = 0.3;                ///< swept sphere [m] (the physical radius)
  void validate() const;              ///< std::invalid_argument naming the field
};

/// Point of the arc from p with horizontal unit heading h and curvature k
/// at arc length s (turning left for k > 0, z constant).
Eigen::Vector3d arc_point(const Eigen::Vector3d& p, const Eigen::Vector3d& h, double k, double s);

/// Whether the sphere swept along the arc over [0, length] stays clear.
bool arc_clear(const GroundTruth& truth, const Eigen::Vector3d& p, const Eigen::Vector3d& h, double k,
               double length, double radius);

/// The share of the spec's escapes from p (heading to the goal `forward`,
/// a horizontal unit vector) that are clear, in [0, 1].
double escape_share(const GroundTruth& truth, const Eigen::Vector3d& p, const Eigen::Vector3d& forward,
                    const EscapeArcSpec& spec);

}  // namespace rappids
