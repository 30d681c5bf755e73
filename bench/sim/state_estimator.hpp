#pragma once
// The state estimate the planner and controller see: truth plus white
// Gaussian noise, drawn independently at every call (seeded).
//   p = p_true + n_p,  v = v_true + n_v,  q = q_true (x) exp(n_theta / 2),
//   w = w_true + n_w  (n_theta a body-frame rotation vector).
// Defaults, a visual-inertial odometry camera (T265-like) at 100 Hz:
// 5 mm, 1 cm/s, 5 mrad (0.3 deg), 5 mrad/s.
#include <cstdint>

#include "bench/sim/rigid_body.hpp"
#include "scenes/random.hpp"

namespace rappids {

struct StateEstimatorNoise {
  double position_sigma_m = 0.005;
  double velocity_sigma_m_s = 0.01;
  double attitude_sigma_rad = 0.005;        ///< per axis of the rotation vector
  double angular_velocity_sigma_rad_s = 0.005;

  void validate() const;
};

class StateEstimator {
 public:
  StateEstimator(const StateEstimatorNoise& noise, std::uint64_t seed);
  /// A noisy copy of `truth` (draws 12 normals: p, v, theta, w; x y z each).
  RigidBodyState estimate(const RigidBodyState& truth);
  const StateEstimatorNoise& noise() const { return noise_; }

 private:
  Eigen::Vector3d normal3();

  StateEstimatorNoise noise_;
  Rng rng_;
};

}  // namespace rappids
