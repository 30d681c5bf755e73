#pragma once
// Control allocation for the X quadcopter: collective thrust c and body
// torque tau_B <-> the four motor thrusts f_i.
//   c = sum f_i,  tau_B = sum p_i x (0, 0, f_i) + (0, 0, sum s_i kappa f_i)
// (p_i the hub positions, s_i the yaw signs of MotorMount, kappa the rotor
// torque coefficient). The 4x4 map is inverted once.
//
// Saturation: allocate() keeps, in order of priority, (1) the collective
// (clamped to [4 f_lo, 4 f_hi]), (2) as much of the roll/pitch torque as
// fits, scaled uniformly, (3) as much of the yaw torque as then fits.
// Torque-only thrust patterns sum to zero, so the collective is preserved.
#include <array>

#include <Eigen/Core>

#include "bench/sim/vehicle_params.hpp"

namespace rappids {

struct MixerResult {
  MotorArray thrusts{};          ///< [N], each in [f_lo, f_hi]
  double roll_pitch_scale = 1.0; ///< fraction of the roll/pitch torque kept [-]
  double yaw_scale = 1.0;        ///< fraction of the yaw torque kept [-]
};

class Mixer {
 public:
  Mixer(const std::array<MotorMount, kMotorCount>& layout, double torque_coefficient_m);

  /// (c, tau_x, tau_y, tau_z) produced by motor thrusts f [N, N m].
  Eigen::Vector4d wrench(const MotorArray& f) const { return A_ * Eigen::Map<const Eigen::Vector4d>(f.data()); }
  /// Motor thrusts for (c, tau_B) within [f_lo, f_hi] per motor (see above).
  MixerResult allocate(double collective_N, const Eigen::Vector3d& torque_B, double f_lo, double f_hi) const;

 private:
  Eigen::Matrix4d A_;
  Eigen::Matrix4d A_inv_;
};

}  // namespace rappids
