#include "bench/sim/imu.hpp"

#include <cmath>
#include <string>

#include "scenes/check.hpp"

namespace rappids {

void ImuParams::validate() const {
  using namespace check;
  non_negative("ImuParams.accel_noise_sigma", accel_noise_sigma);
  non_negative("ImuParams.accel_bias_sigma", accel_bias_sigma);
  non_negative("ImuParams.gyro_noise_sigma", gyro_noise_sigma);
  non_negative("ImuParams.gyro_bias_sigma", gyro_bias_sigma);
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    non_negative(std::string("ImuParams.accel_vibration_amplitude.") + axes[i], accel_vibration_amplitude[i]);
    non_negative(std::string("ImuParams.gyro_vibration_amplitude.") + axes[i], gyro_vibration_amplitude[i]);
  }
}

Imu::Imu(const ImuParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  params_.validate();
  for (int i = 0; i < 3; ++i) accel_bias_[i] = params_.accel_bias_sigma * rng_.normal();
  for (int i = 0; i < 3; ++i) gyro_bias_[i] = params_.gyro_bias_sigma * rng_.normal();
}

ImuSample Imu::measure(double t, const Eigen::Vector3d& specific_force_B, const Eigen::Vector3d& w_B,
                       double rotor_frequency_hz, double dt) {
  constexpr double kTwoPi = 6.283185307179586;
  phase_ = std::fmod(phase_ + kTwoPi * rotor_frequency_hz * dt, kTwoPi);
  const double s = std::sin(phase_);
  ImuSample m;
  m.t = t;
  // Always draw all six normals so the stream does not depend on the sigmas.
  Eigen::Vector3d na, ng;
  for (int i = 0; i < 3; ++i) na[i] = rng_.normal();
  for (int i = 0; i < 3; ++i) ng[i] = rng_.normal();
  m.specific_force_B = specific_force_B + accel_bias_ + params_.accel_noise_sigma * na +
                       s * params_.accel_vibration_amplitude;
  m.angular_velocity_B = w_B + gyro_bias_ + params_.gyro_noise_sigma * ng + s * params_.gyro_vibration_amplitude;
  return m;
}

}  // namespace rappids
