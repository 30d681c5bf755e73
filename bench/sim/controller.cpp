#include "bench/sim/controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "scenes/check.hpp"

namespace rappids {

void ControllerGains::validate() const {
  using namespace check;
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    positive(std::string("ControllerGains.position_kp.") + axes[i], position_kp[i]);
    positive(std::string("ControllerGains.velocity_kd.") + axes[i], velocity_kd[i]);
    positive(std::string("ControllerGains.attitude_kp.") + axes[i], attitude_kp[i]);
    positive(std::string("ControllerGains.rate_kp.") + axes[i], rate_kp[i]);
  }
  if (!(max_tilt_rad > 0.0 && max_tilt_rad < 1.5)) fail("ControllerGains.max_tilt_rad", "must be in (0, 1.5)", max_tilt_rad);
  positive("ControllerGains.min_vertical_accel_m_s2", min_vertical_accel_m_s2);
  positive("ControllerGains.max_rate_rad_s", max_rate_rad_s);
}

Controller::Controller(const ControllerGains& gains, const VehicleParams& vehicle, const MotorParams& motor)
    : gains_(gains),
      mass_(vehicle.mass_kg),
      g_W_(vehicle.gravity_W()),
      J_(vehicle.inertia_B()),
      curve_(motor.curve),
      mixer_(vehicle.motor_layout(), motor.torque_coefficient_m) {
  gains_.validate();
  vehicle.validate();
  motor.validate();
}

ControlOutput Controller::compute(const ControlReference& ref, const RigidBodyState& est, double K) const {
  ControlOutput out;
  // 1. Position PD.
  out.a_des_W = ref.a_W + gains_.position_kp.cwiseProduct(ref.p_W - est.p_W) +
                gains_.velocity_kd.cwiseProduct(ref.v_W - est.v_W);
  // 2. Thrust vector with tilt limit.
  Eigen::Vector3d f_W = mass_ * (out.a_des_W - g_W_);
  bool clamped = f_W.z() < mass_ * gains_.min_vertical_accel_m_s2;
  f_W.z() = std::max(f_W.z(), mass_ * gains_.min_vertical_accel_m_s2);
  const double f_xy = std::hypot(f_W.x(), f_W.y());
  const double f_xy_max = f_W.z() * std::tan(gains_.max_tilt_rad);
  if (f_xy > f_xy_max) {
    f_W.x() *= f_xy_max / f_xy;
    f_W.y() *= f_xy_max / f_xy;
    clamped = true;
  }
  const double f_norm = f_W.norm();
  const Eigen::Matrix3d R_WB = est.q_WB.toRotationMatrix();
  const double collective = std::max(0.0, f_W.dot(R_WB.col(2)));
  // 3. Desired attitude.
  const Eigen::Vector3d z_D = f_W / f_norm;
  const Eigen::Vector3d x_C(std::cos(ref.yaw), std::sin(ref.yaw), 0.0);
  const Eigen::Vector3d y_D = z_D.cross(x_C).normalized();  // |z_D . x_C| < 1 by the tilt limit
  const Eigen::Vector3d x_D = y_D.cross(z_D);
  Eigen::Matrix3d R_WD;
  R_WD << x_D, y_D, z_D;
  out.q_WD = Eigen::Quaterniond(R_WD).normalized();
  // 4. Attitude P + jerk feedforward.
  Eigen::Quaterniond q_e = est.q_WB.conjugate() * out.q_WD;
  if (q_e.w() < 0.0) q_e.coeffs() = -q_e.coeffs();
  // The feedforward is the rate of the UNclamped thrust direction: with a
  // clamp active it would turn the vehicle on, beyond the tilt limit (issue
  // 10: 5.7 rad/s of feedforward roll carried the vehicle from 8 to 89 deg
  // against the attitude P), so it is dropped then.
  const Eigen::Vector3d zdot =
      clamped ? Eigen::Vector3d::Zero() : Eigen::Vector3d(mass_ * (ref.j_W - ref.j_W.dot(z_D) * z_D) / f_norm);
  const Eigen::Vector3d w_ff_D(-zdot.dot(y_D), zdot.dot(x_D), 0.0);
  Eigen::Vector3d w_des = 2.0 * gains_.attitude_kp.cwiseProduct(q_e.vec()) + q_e * w_ff_D;
  const double w_norm = w_des.norm();
  if (w_norm > gains_.max_rate_rad_s) w_des *= gains_.max_rate_rad_s / w_norm;
  out.w_des_B = w_des;
  // 5. Rate P.
  out.torque_B = J_ * gains_.rate_kp.cwiseProduct(w_des - est.w_B) + est.w_B.cross(J_ * est.w_B);
  // 6. Mixing and thrust-model inversion.
  const double f_lo = std::max(0.0, curve_.thrust(0.0, K));
  const double f_hi = curve_.thrust(1.0, K);
  const MixerResult mix = mixer_.allocate(collective, out.torque_B, f_lo, f_hi);
  out.motor_thrusts = mix.thrusts;
  out.collective_thrust_N = 0.0;
  for (int i = 0; i < kMotorCount; ++i) {
    out.motor_commands[i] = curve_.command(mix.thrusts[i], K);
    out.collective_thrust_N += mix.thrusts[i];
  }
  return out;
}

}  // namespace rappids
