#pragma once
// 6-DoF rigid-body dynamics with a fixed-step classic RK4 integrator.
//   p_W' = v_W
//   v_W' = F_W / m + g_W
//   q_WB' = q_WB (x) (0, w_B) / 2
//   w_B' = J^-1 (tau_B - w_B x J w_B)
// F_W is the external force without gravity (thrust + drag, in W), tau_B the
// torque about the centre of mass in B. The quaternion is renormalised after
// every step.
//
// Accuracy: RK4's local error is O(h^5). At h = 1 ms the fastest dynamics
// the vehicle has (rate-loop bandwidth ~20 rad/s, body rates of a few rad/s;
// the 30 ms motor lag is integrated exactly by the caller) give
// (lambda h)^5 < 1e-8 per step, i.e. relative errors < 1e-6 over minutes;
// free fall (a polynomial of degree 2) is integrated exactly up to rounding.
// test_rigid_body checks both.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rappids {

struct RigidBodyState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();           ///< position of B in W [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();           ///< velocity of B in W [m/s]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude, rotates B to W
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();           ///< angular velocity in B [rad/s]
};

/// External wrench without gravity.
struct Wrench {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();   ///< [N]
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();  ///< about the CoM [N m]
};

struct MassProperties {
  double mass_kg = 1.0;
  Eigen::Matrix3d inertia_B = Eigen::Matrix3d::Identity();  ///< [kg m^2], symmetric positive definite
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};              ///< [m/s^2]
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Time derivative of a RigidBodyState (quaternion as raw coefficients).
struct RigidBodyRate {
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  Eigen::Vector4d dq = Eigen::Vector4d::Zero();  ///< Eigen coeffs order (x, y, z, w)
  Eigen::Vector3d dw = Eigen::Vector3d::Zero();
};

class RigidBody {
 public:
  explicit RigidBody(const MassProperties& props, const RigidBodyState& initial = {});

  const RigidBodyState& state() const { return x_; }
  void set_state(const RigidBodyState& x) { x_ = x; x_.q_WB.normalize(); }
  const MassProperties& properties() const { return props_; }

  /// Derivative for a given state and wrench.
  RigidBodyRate derivative(const RigidBodyState& x, const Wrench& wrench) const;
  /// Acceleration of the CoM in W for a wrench [m/s^2].
  Eigen::Vector3d acceleration_W(const Wrench& wrench) const {
    return wrench.force_W / props_.mass_kg + props_.gravity_W;
  }

  /// One RK4 step of length dt. `wrench(h, x)` returns the wrench at time h
  /// in [0, dt] after the start of the step for the stage state x; it is
  /// called at h = 0, dt/2 (twice) and dt.
  template <class WrenchFn>
  void step(double dt, WrenchFn&& wrench) {
    const RigidBodyState x0 = x_;
    const RigidBodyRate k1 = derivative(x0, wrench(0.0, x0));
    const RigidBodyState x1 = advanced(x0, k1, 0.5 * dt);
    const RigidBodyRate k2 = derivative(x1, wrench(0.5 * dt, x1));
    const RigidBodyState x2 = advanced(x0, k2, 0.5 * dt);
    const RigidBodyRate k3 = derivative(x2, wrench(0.5 * dt, x2));
    const RigidBodyState x3 = advanced(x0, k3, dt);
    const RigidBodyRate k4 = derivative(x3, wrench(dt, x3));
    combine(x0, k1, k2, k3, k4, dt);
  }

  double kinetic_energy() const;
  /// Angular momentum about the CoM in W [kg m^2/s].
  Eigen::Vector3d angular_momentum_W() const;

 private:
  static RigidBodyState advanced(const RigidBodyState& x, const RigidBodyRate& k, double h);
  void combine(const RigidBodyState& x0, const RigidBodyRate& k1, const RigidBodyRate& k2,
               const RigidBodyRate& k3, const RigidBodyRate& k4, double dt);

  MassProperties props_;
  Eigen::Matrix3d inertia_inv_B_;
  RigidBodyState x_;
};

}  // namespace rappids
