#pragma once
// Physical parameters of the simulated quadcopter (the paper's vehicle,
// Sec. IV-A: 2.4 kg, 382 mm motor-to-motor diagonal, 229 mm propellers) and
// the quantities derived from them: inertia, motor layout, drag.
//
// Inertia (derived, not guessed): four point-mass motors (motor + prop + ESC
// share, `motor_mass_kg` each) at the ends of the arms, arm length d/2 with d
// the diagonal, in an X layout at (+-L, +-L, 0), L = d / (2 sqrt 2); the rest
// of the mass is a solid central box of `body_size_m` (x, y, z):
//   Jxx = 4 m_m L^2 + m_b (sy^2 + sz^2) / 12
//   Jyy = 4 m_m L^2 + m_b (sx^2 + sz^2) / 12
//   Jzz = 4 m_m (2 L^2) + m_b (sx^2 + sy^2) / 12
// With the defaults: Jxx = 0.01271, Jyy = 0.01563, Jzz = 0.02501 kg m^2
// (asymmetric, which the torque-free test relies on).
//
// Drag (flat-plate estimate): along each body axis i a quadratic drag
//   F_i = -(k_lin_i + k_quad_i |v_i|) v_i,  k_quad_i = rho C_d A_i / 2,
// with v the air-relative velocity in B, C_d = 1.1 (a flat plate normal to
// the flow; Hoerner gives 1.17 for a square plate) and A_i the area the
// vehicle shows along axis i: frontal (y-z) 0.025 m^2 = body 0.15 x 0.10 m +
// camera, legs, two arms; side (x-z) 0.03 m^2; top (x-y) 0.05 m^2 = body
// 0.20 x 0.15 m + four arms and motors. Defaults: k_quad = (0.0168, 0.0202,
// 0.0337) N s^2/m^2, i.e. about 0.15 N (0.06 m/s^2) at 3 m/s forward. The
// linear (rotor-drag) term is 0 by default.
#include <array>
#include <string>

#include <Eigen/Core>

namespace rappids {

/// One motor's mounting: rotor hub position in B and the sign of the
/// reaction (drag) torque about z_B per newton of thrust: -1 for a rotor
/// spinning counter-clockwise seen from above (+z), +1 for clockwise.
struct MotorMount {
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  ///< [m]
  double yaw_sign = 1.0;                          ///< [-]
};

inline constexpr int kMotorCount = 4;
using MotorArray = std::array<double, kMotorCount>;

struct VehicleParams {
  double mass_kg = 2.4;                 ///< total mass [kg]
  double motor_diagonal_m = 0.382;      ///< motor-to-motor diagonal [m]
  double prop_diameter_m = 0.229;       ///< propeller diameter [m] (9 in)
  double motor_mass_kg = 0.10;          ///< per motor, lumped at the hub [kg]
  Eigen::Vector3d body_size_m{0.20, 0.15, 0.10};  ///< central box x, y, z [m]
  double gravity_m_s2 = 9.81;           ///< |g|; g_W = (0, 0, -gravity) [m/s^2]
  double air_density_kg_m3 = 1.225;     ///< sea level, 15 C [kg/m^3]
  double drag_coefficient = 1.1;        ///< flat-plate C_d [-]
  Eigen::Vector3d drag_area_m2{0.025, 0.03, 0.05};  ///< area seen along x_B, y_B, z_B [m^2]
  Eigen::Vector3d linear_drag_N_s_m{0.0, 0.0, 0.0};  ///< k_lin along x_B, y_B, z_B [N s/m]

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;

  double arm_length_m() const { return 0.5 * motor_diagonal_m; }
  Eigen::Vector3d gravity_W() const { return {0.0, 0.0, -gravity_m_s2}; }
  /// Rotor disk area pi D^2 / 4 [m^2].
  double disk_area_m2() const;
  /// Inertia about the centre of mass in B (derivation above) [kg m^2].
  Eigen::Matrix3d inertia_B() const;
  /// rho C_d A_i / 2 per body axis [N s^2/m^2].
  Eigen::Vector3d quadratic_drag_N_s2_m2() const;
  /// X layout, PX4 order: 0 front-right (CCW), 1 rear-left (CCW),
  /// 2 front-left (CW), 3 rear-right (CW); x_B forward, y_B left.
  std::array<MotorMount, kMotorCount> motor_layout() const;
  /// Drag force in B for an air-relative velocity v_B [N].
  Eigen::Vector3d drag_force_B(const Eigen::Vector3d& v_B) const;
};

}  // namespace rappids
