#pragma once
// The cascaded flight controller, run at 100 Hz (the paper, Sec. IV-A:
// position PD, attitude P, angular-velocity P).
//  1. a_des = a_ref + Kp (p_ref - p) + Kd (v_ref - v)                (W)
//  2. f_W = m (a_des - g_W), tilt-limited: f_z >= m min_vertical_accel and
//     |f_xy| <= f_z tan(max_tilt); collective c = f_W . z_B (projected on
//     the estimated body z axis).
//  3. Desired attitude: z_D = f_W / |f_W|, heading from the reference yaw:
//     y_D = z_D x (cos psi, sin psi, 0) normalised, x_D = y_D x z_D.
//  4. Attitude P: q_e = q_WB^-1 q_WD (shortest), w_des = 2 Ka (.) vec(q_e)
//     + the feedforward rate from the reference jerk (zero if not given):
//     dz_D/dt = m (j - (j . z_D) z_D) / |f_W|, w_ff = (-dz_D . y_D, dz_D . x_D, 0)
//     in D, rotated into B; |w_des| clamped to max_rate. The feedforward is
//     dropped while a step-2 clamp is active (it is the rate of the
//     unclamped direction and would turn the vehicle beyond the tilt limit).
//  5. Rate P: tau_B = J Kr (.) (w_des - w) + w x J w.
//  6. Mixing (mixer.hpp) within [f(0), f(1)] of the thrust model with gain
//     K, then each motor's command u_i = f^-1(f_i; K) (ThrustCurve::command).
// The gain K = k_V k_M comes from thrust adaptation (1 when it is off).
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "bench/sim/mixer.hpp"
#include "bench/sim/motor.hpp"
#include "bench/sim/rigid_body.hpp"
#include "bench/sim/vehicle_params.hpp"

namespace rappids {

/// What the vehicle should do now: a sample of the tracked trajectory.
struct ControlReference {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< feedforward [m/s^2]
  Eigen::Vector3d j_W = Eigen::Vector3d::Zero();  ///< optional feedforward jerk [m/s^3]
  double yaw = 0.0;                               ///< heading of x_B about z_W [rad]
};

struct ControllerGains {
  Eigen::Vector3d position_kp{6.0, 6.0, 8.0};   ///< [1/s^2]
  Eigen::Vector3d velocity_kd{4.0, 4.0, 5.0};   ///< [1/s]
  Eigen::Vector3d attitude_kp{6.0, 6.0, 4.0};  ///< roll, pitch, yaw [1/s]
  Eigen::Vector3d rate_kp{20.0, 20.0, 10.0};     ///< [1/s]
  double max_tilt_rad = 0.6;                     ///< ~34 deg
  double min_vertical_accel_m_s2 = 2.0;          ///< floor of f_z / m [m/s^2]
  double max_rate_rad_s = 6.0;                   ///< |w_des| limit [rad/s]

  void validate() const;
};

struct ControlOutput {
  MotorArray motor_commands{};     ///< u_i in [0, 1]
  MotorArray motor_thrusts{};      ///< thrusts the commands should give per the model [N]
  double collective_thrust_N = 0;  ///< sum of motor_thrusts: the "last collective thrust command" c
  Eigen::Vector3d a_des_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WD = Eigen::Quaterniond::Identity();  ///< desired attitude
  Eigen::Vector3d w_des_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();        ///< requested torque [N m]
};

class Controller {
 public:
  Controller(const ControllerGains& gains, const VehicleParams& vehicle, const MotorParams& motor);

  /// One control update from the estimated state; K is the thrust-model gain.
  ControlOutput compute(const ControlReference& ref, const RigidBodyState& estimate, double K) const;

  const ControllerGains& gains() const { return gains_; }
  const Mixer& mixer() const { return mixer_; }

 private:
  ControllerGains gains_;
  double mass_;
  Eigen::Vector3d g_W_;
  Eigen::Matrix3d J_;
  ThrustCurve curve_;
  Mixer mixer_;
};

}  // namespace rappids
