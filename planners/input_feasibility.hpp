#pragma once
// Input feasibility of a motion primitive (Mueller, Hehn, D'Andrea, T-RO 2015,
// Sec. V): the mass-normalised collective thrust |s''(t) - g| must stay in
// [f_min, f_max] and the roll/pitch body rate below w_max on [0, T]; and the
// thrust direction within max_tilt of the vertical -g/|g|. The controller
// clamps its thrust vector to a tilt cone (bench/sim/controller.hpp), so a
// trajectory asking for more cannot be tracked: without this limit the
// planner certified trajectories asking for 75-85 deg of tilt at 1-2 m/s^2
// of vertical thrust, and tracking them flipped the vehicle (issue 10).
#include <array>

#include <Eigen/Core>

#include "planners/trajectory.hpp"
#include "scenes/fields.hpp"

namespace rappids {

struct InputLimits {
  double f_min = 5.0;               ///< minimum mass-normalised collective thrust [m/s^2]
  double f_max = 30.0;              ///< maximum mass-normalised collective thrust [m/s^2]
  double w_max = 20.0;              ///< maximum roll/pitch body rate [rad/s]
  double min_section_time = 0.02;   ///< shortest section the recursion examines [s]
  /// Largest angle between the thrust s'' - g and the vertical [rad]; >= pi
  /// disables the check. 0.5 rad (29 deg) stays 0.1 rad inside the
  /// controller's default tilt clamp (0.6 rad), leaving room for feedback.
  double max_tilt = 0.5;

  /// What each field must be: the one list validate(), the suite parser
  /// (`planner` section) and run.json (`planner.input_limits`) use
  /// (scenes/fields.hpp).
  static constexpr auto field_table() {
    using L = InputLimits;
    using namespace fields;
    return std::array{
        number("f_min", &L::f_min, non_negative(), "m/s^2"),
        number("f_max", &L::f_max, positive(), "m/s^2"),
        number("w_max", &L::w_max, positive(), "rad/s"),
        number("min_section_time", &L::min_section_time, positive(), "s"),
        number("max_tilt", &L::max_tilt, positive(), "rad"),
    };
  }
  /// Throws std::invalid_argument naming the field: the table's
  /// requirements, then f_max > f_min.
  void validate() const;
};

enum class InputFeasibility {
  kFeasible,         ///< proven within all limits on [0, T]
  kThrustTooLow,     ///< proven: thrust < f_min somewhere
  kThrustTooHigh,    ///< proven: thrust > f_max somewhere
  kBodyRateTooHigh,  ///< proven: body rate > w_max somewhere (exact at a checked time)
  kTiltTooHigh,      ///< proven: thrust tilted beyond max_tilt (exact at a checked time)
  kIndeterminable,   ///< not decided down to min_section_time (treat as infeasible)
};

/// "feasible", "thrust_too_low", ... (for logs and records).
const char* to_string(InputFeasibility r);

/// Recursive interval bounding. `gravity` is the gravity vector in the
/// trajectory's frame ((0, 0, -9.81) in W; R_CW times that in the camera
/// frame C). On a section the per-axis range of s'' (exact: extrema at the
/// roots of the jerk quadratic) bounds the thrust from below and above; the
/// body rate is bounded by max|s'''| / min thrust. Sections that are neither
/// proven feasible nor infeasible are halved down to min_section_time.
/// Infeasibility proofs: a per-axis extreme (or the thrust at a checked time)
/// beyond a thrust limit, the whole section's thrust below f_min, or the
/// exact body rate |n x s'''| / |s'' - g| above w_max at a checked time
/// (0, T and every split point), or the exact tilt above max_tilt at a
/// checked time. The tilt is proven within the limit on a section when the
/// least vertical thrust component (exact: its extrema are at the roots of
/// the vertical jerk) is at least cos(max_tilt) times the bound on |s'' - g|. Reports the first failure found (checked
/// times before sections, earlier sections first). Does not allocate.
InputFeasibility check_input_feasibility(const Trajectory& traj, const Eigen::Vector3d& gravity,
                                         const InputLimits& limits);

/// The same check, also saying how much work it took: the sections it
/// bounded (the whole trajectory is one; every halving adds two). The
/// planner's cost model counts them (planners/cost_counts.hpp).
struct InputFeasibilityWork {
  InputFeasibility result = InputFeasibility::kIndeterminable;
  int sections = 0;  ///< check_section evaluations, >= 0
};
InputFeasibilityWork check_input_feasibility_work(const Trajectory& traj, const Eigen::Vector3d& gravity,
                                                  const InputLimits& limits);

}  // namespace rappids
