#pragma once
// The commanded yaw (the paper, Sec. III-C).
//  goal:  psi = atan2(G_y - y, G_x - x), always facing the goal; within
//         `hold_distance_m` of the goal (horizontally) the last yaw is held,
//         since the bearing becomes ill-defined there;
//  fixed: psi = fixed_yaw_rad.
#include <string>

#include <Eigen/Core>

namespace rappids {

enum class YawMode { kGoal, kFixed };

/// "goal", "fixed".
std::string to_string(YawMode mode);
/// Inverse of to_string; throws std::invalid_argument listing the valid names.
YawMode yaw_mode_from_string(const std::string& name);

struct YawPolicyConfig {
  YawMode mode = YawMode::kGoal;
  double fixed_yaw_rad = 0.0;     ///< used in fixed mode, and as the initial held yaw [rad]
  double hold_distance_m = 0.5;   ///< goal mode: hold the yaw closer than this [m]

  void validate() const;
};

class YawPolicy {
 public:
  YawPolicy(const YawPolicyConfig& config, const Eigen::Vector3d& goal_W);
  /// The yaw to command at position p_W [rad], in [-pi, pi].
  double desired_yaw(const Eigen::Vector3d& p_W);
  const YawPolicyConfig& config() const { return config_; }

 private:
  YawPolicyConfig config_;
  Eigen::Vector3d goal_W_;
  double held_yaw_;
};

}  // namespace rappids
