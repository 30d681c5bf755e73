#include "bench/sim/yaw_policy.hpp"

#include <cmath>
#include <stdexcept>

#include "scenes/check.hpp"

namespace rappids {

std::string to_string(YawMode mode) {
  switch (mode) {
    case YawMode::kGoal: return "goal";
    case YawMode::kFixed: return "fixed";
  }
  return "?";
}

YawMode yaw_mode_from_string(const std::string& name) {
  for (auto m : {YawMode::kGoal, YawMode::kFixed})
    if (to_string(m) == name) return m;
  throw std::invalid_argument("unknown yaw mode '" + name + "'; valid: goal, fixed");
}

void YawPolicyConfig::validate() const {
  check::finite("YawPolicyConfig.fixed_yaw_rad", fixed_yaw_rad);
  check::non_negative("YawPolicyConfig.hold_distance_m", hold_distance_m);
}

YawPolicy::YawPolicy(const YawPolicyConfig& config, const Eigen::Vector3d& goal_W)
    : config_(config), goal_W_(goal_W), held_yaw_(std::remainder(config.fixed_yaw_rad, 2.0 * M_PI)) {
  config_.validate();
  for (int i = 0; i < 3; ++i) check::finite("YawPolicy goal_W", goal_W[i]);
}

double YawPolicy::desired_yaw(const Eigen::Vector3d& p_W) {
  if (config_.mode == YawMode::kFixed) return held_yaw_;
  const double dx = goal_W_.x() - p_W.x(), dy = goal_W_.y() - p_W.y();
  if (std::hypot(dx, dy) > config_.hold_distance_m) held_yaw_ = std::atan2(dy, dx);
  return held_yaw_;
}

}  // namespace rappids
