#pragma once
// Where the planner's initial acceleration a0 comes from (the paper, Sec. III-D).
//  imu:            a0 = R_WB c_B + g_W from the latest raw IMU sample and the
//                  estimated attitude (noisy: noise, bias, vibration);
//  thrust-command: a0 = c z_B / m + g_W from the last collective thrust
//                  command c and the estimated body z axis (the paper's
//                  choice; it writes "- g" with g pointing up);
//  truth:          the true acceleration (an oracle, for reference).
// g_W = (0, 0, -9.81) m/s^2 here.
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rappids {

enum class AccelerationSource { kImu, kThrustCommand, kTruth };

/// "imu", "thrust-command", "truth".
std::string to_string(AccelerationSource source);
/// Inverse of to_string; throws std::invalid_argument listing the valid names.
AccelerationSource acceleration_source_from_string(const std::string& name);

/// R_WB c_B + g_W.
Eigen::Vector3d acceleration_from_imu(const Eigen::Vector3d& specific_force_B, const Eigen::Quaterniond& q_WB,
                                      const Eigen::Vector3d& gravity_W);
/// c z_B / m + g_W.
Eigen::Vector3d acceleration_from_thrust_command(double collective_thrust_N, const Eigen::Quaterniond& q_WB,
                                                 double mass_kg, const Eigen::Vector3d& gravity_W);

/// Everything the three sources need.
struct AccelerationInputs {
  Eigen::Vector3d imu_specific_force_B = Eigen::Vector3d::Zero();  ///< latest raw sample [m/s^2]
  Eigen::Quaterniond q_WB_estimate = Eigen::Quaterniond::Identity();
  double collective_thrust_N = 0.0;                                ///< last command [N]
  double mass_kg = 1.0;
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};
  Eigen::Vector3d true_acceleration_W = Eigen::Vector3d::Zero();
};

Eigen::Vector3d estimate_acceleration(AccelerationSource source, const AccelerationInputs& in);

}  // namespace rappids
