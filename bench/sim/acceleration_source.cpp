#include "bench/sim/acceleration_source.hpp"

#include <stdexcept>

namespace rappids {

std::string to_string(AccelerationSource source) {
  switch (source) {
    case AccelerationSource::kImu: return "imu";
    case AccelerationSource::kThrustCommand: return "thrust-command";
    case AccelerationSource::kTruth: return "truth";
  }
  return "?";
}

AccelerationSource acceleration_source_from_string(const std::string& name) {
  for (auto s : {AccelerationSource::kImu, AccelerationSource::kThrustCommand, AccelerationSource::kTruth})
    if (to_string(s) == name) return s;
  throw std::invalid_argument("unknown acceleration source '" + name + "'; valid: imu, thrust-command, truth");
}

Eigen::Vector3d acceleration_from_imu(const Eigen::Vector3d& specific_force_B, const Eigen::Quaterniond& q_WB,
                                      const Eigen::Vector3d& gravity_W) {
  return q_WB * specific_force_B + gravity_W;
}

Eigen::Vector3d acceleration_from_thrust_command(double collective_thrust_N, const Eigen::Quaterniond& q_WB,
                                                 double mass_kg, const Eigen::Vector3d& gravity_W) {
  return (collective_thrust_N / mass_kg) * (q_WB * Eigen::Vector3d::UnitZ()) + gravity_W;
}

Eigen::Vector3d estimate_acceleration(AccelerationSource source, const AccelerationInputs& in) {
  switch (source) {
    case AccelerationSource::kImu: return acceleration_from_imu(in.imu_specific_force_B, in.q_WB_estimate, in.gravity_W);
    case AccelerationSource::kThrustCommand:
      return acceleration_from_thrust_command(in.collective_thrust_N, in.q_WB_estimate, in.mass_kg, in.gravity_W);
    case AccelerationSource::kTruth: return in.true_acceleration_W;
  }
  return in.true_acceleration_W;
}

}  // namespace rappids
