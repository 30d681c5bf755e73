#pragma once
// When an episode ends, and how: the checks the loop makes after every
// physics substep (diverged, collision) and after every control step
// (reached), against the mission's envelope and goal and the scene's ground
// truth. The loop only asks; the decision and its message are made here.
#include <limits>
#include <optional>
#include <string>

#include "bench/harness/contact_monitor.hpp"
#include "bench/harness/episode_config.hpp"
#include "bench/harness/episode_observer.hpp"
#include "bench/harness/world.hpp"
#include "metrics/records.hpp"

namespace rappids {

/// An ended episode: how, when [s], and the record's end_message.
struct EndDecision {
  EpisodeEnd end = EpisodeEnd::kTimeout;
  double t_s = 0;
  std::string message;
  std::optional<Contact> contact;  ///< iff end == kCollision
  /// Known here for reached and diverged; collisions and timeouts are
  /// classified by EndCauseClassifier (unknown until then).
  EndCause cause = EndCause::kUnknown;
};

class EndConditions {
 public:
  /// `world` and `settings` must outlive this object.
  EndConditions(const World& world, const EpisodeSettings& settings)
      : world_(world), set_(settings), contact_(world.truth) {}

  /// After a physics substep: the state is non-finite, flipped (body z
  /// pointing down), beyond the mission area plus bounds_margin_m, more than
  /// 1 m below or bounds_margin_m above the mission's ground; the cause
  /// (non-finite, flipped, out-of-bounds-x/y, below-ground, above-ceiling)
  /// and the message "<cause>: <value against the bound>".
  std::optional<EndDecision> diverged(const RigidBodyState& x, double t) const;
  /// After a physics substep from p_prev (at t_prev) to x (at t): the
  /// physical radius touched a surface on the way (exact contact time).
  std::optional<EndDecision> collision(const Eigen::Vector3d& p_prev, double t_prev, const RigidBodyState& x,
                                       double t) const;
  /// After a control step: within goal_tolerance_m of the goal and slower
  /// than goal_speed_mps. Also remembers the first time within tolerance.
  std::optional<EndDecision> reached(const RigidBodyState& x, double t);

  /// The first time the vehicle came within goal_tolerance_m [s], NaN if never.
  double first_in_goal_s() const { return first_in_goal_s_; }

 private:
  const World& world_;
  const EpisodeSettings& set_;
  double first_in_goal_s_ = std::numeric_limits<double>::quiet_NaN();
  /// collision()'s queries (state that does not change its answers).
  mutable ContactMonitor contact_;
};

}  // namespace rappids
