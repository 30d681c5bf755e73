#include "bench/sim/state_estimator.hpp"

#include "scenes/check.hpp"

namespace rappids {

void StateEstimatorNoise::validate() const {
  using namespace check;
  non_negative("StateEstimatorNoise.position_sigma_m", position_sigma_m);
  non_negative("StateEstimatorNoise.velocity_sigma_m_s", velocity_sigma_m_s);
  in_range("StateEstimatorNoise.attitude_sigma_rad", attitude_sigma_rad, 0.0, 0.5);
  non_negative("StateEstimatorNoise.angular_velocity_sigma_rad_s", angular_velocity_sigma_rad_s);
}

StateEstimator::StateEstimator(const StateEstimatorNoise& noise, std::uint64_t seed) : noise_(noise), rng_(seed) {
  noise_.validate();
}

Eigen::Vector3d StateEstimator::normal3() {
  Eigen::Vector3d n;
  for (int i = 0; i < 3; ++i) n[i] = rng_.normal();
  return n;
}

RigidBodyState StateEstimator::estimate(const RigidBodyState& truth) {
  RigidBodyState e = truth;
  e.p_W += noise_.position_sigma_m * normal3();
  e.v_W += noise_.velocity_sigma_m_s * normal3();
  const Eigen::Vector3d theta = noise_.attitude_sigma_rad * normal3();
  const double angle = theta.norm();
  if (angle > 0.0) e.q_WB = (truth.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle))).normalized();
  e.w_B += noise_.angular_velocity_sigma_rad_s * normal3();
  return e;
}

}  // namespace rappids
