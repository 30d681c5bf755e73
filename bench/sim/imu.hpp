#pragma once
// Accelerometer + gyroscope at the centre of mass, sampled at the physics rate.
//   c_B = R_BW (a_W - g_W) + b_a + n_a + A_a sin(phi)
//   w_m = w_B + b_g + n_g + A_g sin(phi)
// b: a bias drawn once per episode from N(0, bias_sigma^2) per axis (seeded);
// n: white noise N(0, noise_sigma^2) per axis and sample; the vibration is a
// sinusoid of per-axis amplitude A (same phase on all axes) whose phase
// advances with the mean rotor frequency, phi += 2 pi f_rot dt per sample.
// Defaults: 0.05 m/s^2 noise and bias, vibration (0.3, 0.3, 0.8) m/s^2
// (soft-mounted flight controller); gyro 0.003 rad/s noise, 0.002 rad/s bias,
// (0.02, 0.02, 0.01) rad/s vibration.
#include <cstdint>

#include <Eigen/Core>

#include "scenes/random.hpp"

namespace rappids {

struct ImuParams {
  double accel_noise_sigma = 0.05;   ///< per sample, per axis [m/s^2]
  double accel_bias_sigma = 0.05;    ///< per episode, per axis [m/s^2]
  Eigen::Vector3d accel_vibration_amplitude{0.3, 0.3, 0.8};  ///< [m/s^2]
  double gyro_noise_sigma = 0.003;   ///< per sample, per axis [rad/s]
  double gyro_bias_sigma = 0.002;    ///< per episode, per axis [rad/s]
  Eigen::Vector3d gyro_vibration_amplitude{0.02, 0.02, 0.01};  ///< [rad/s]

  void validate() const;
};

struct ImuSample {
  double t = 0.0;                                              ///< [s]
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();  ///< c_B [m/s^2]
  Eigen::Vector3d angular_velocity_B = Eigen::Vector3d::Zero();  ///< [rad/s]
};

class Imu {
 public:
  /// Draws the biases from `seed` (accelerometer x, y, z then gyro x, y, z).
  Imu(const ImuParams& params, std::uint64_t seed);

  /// Advances the vibration phase by 2 pi f_rot dt, then returns a sample of
  /// the true specific force c_B and angular velocity w_B at time t.
  ImuSample measure(double t, const Eigen::Vector3d& specific_force_B, const Eigen::Vector3d& w_B,
                    double rotor_frequency_hz, double dt);

  const ImuParams& params() const { return params_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  double vibration_phase() const { return phase_; }

 private:
  ImuParams params_;
  Rng rng_;
  Eigen::Vector3d accel_bias_;
  Eigen::Vector3d gyro_bias_;
  double phase_ = 0.0;
};

}  // namespace rappids
