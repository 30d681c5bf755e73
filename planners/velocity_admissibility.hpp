#pragma once
// Velocity admissibility (the paper, Sec. II-B): a per-axis speed limit that
// keeps visual-inertial odometry stable. Per axis the extrema of v(t) on
// [0, T] are at 0, T and the real roots of the cubic a(t) = 0.
//
// The limit is per axis of the frame the trajectory is expressed in, so it is
// frame dependent (a diagonal motion at |v| = 4 m/s passes an axis limit of
// 3 m/s in a frame rotated by 45 degrees about z, fails in another): the
// planner passes the trajectory expressed in the world frame W.
#include <Eigen/Core>

#include "planners/trajectory.hpp"

namespace rappids {

struct VelocityLimit {
  bool enabled = true;  ///< false: every trajectory is admissible
  double v_max = 3.0;   ///< per-axis speed limit [m/s]
  /// Throws std::invalid_argument naming the field: v_max finite and > 0.
  void validate() const;
};

/// true iff |v_i(t)| <= v_max for every axis i and every t in [0, T]
/// (or the limit is disabled). Does not allocate.
bool velocity_admissible(const Trajectory& traj, const VelocityLimit& limit);

/// max over t in [0, T] of |v_i(t)| per axis i (the same analysis, all axes).
Eigen::Vector3d max_abs_axis_velocity(const Trajectory& traj);

}  // namespace rappids
