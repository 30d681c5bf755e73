#include "bench/sim/rigid_body.hpp"

#include <Eigen/Eigenvalues>

#include "scenes/check.hpp"

namespace rappids {

void MassProperties::validate() const {
  using namespace check;
  positive("MassProperties.mass_kg", mass_kg);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) finite("MassProperties.inertia_B", inertia_B(i, j));
  if ((inertia_B - inertia_B.transpose()).cwiseAbs().maxCoeff() > 1e-12 * inertia_B.cwiseAbs().maxCoeff())
    fail("MassProperties.inertia_B", "must be symmetric; max asymmetry",
         (inertia_B - inertia_B.transpose()).cwiseAbs().maxCoeff());
  const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia_B).eigenvalues().minCoeff();
  if (!(lmin > 0.0)) fail("MassProperties.inertia_B", "must be positive definite; smallest eigenvalue", lmin);
  for (int i = 0; i < 3; ++i) finite("MassProperties.gravity_W", gravity_W[i]);
}

RigidBody::RigidBody(const MassProperties& props, const RigidBodyState& initial)
    : props_(props), x_(initial) {
  props_.validate();
  inertia_inv_B_ = props_.inertia_B.inverse();
  x_.q_WB.normalize();
}

RigidBodyRate RigidBody::derivative(const RigidBodyState& x, const Wrench& wrench) const {
  RigidBodyRate r;
  r.dp = x.v_W;
  r.dv = wrench.force_W / props_.mass_kg + props_.gravity_W;
  const Eigen::Quaterniond w_quat(0.0, x.w_B.x(), x.w_B.y(), x.w_B.z());
  r.dq = 0.5 * (x.q_WB * w_quat).coeffs();
  const Eigen::Vector3d Jw = props_.inertia_B * x.w_B;
  r.dw = inertia_inv_B_ * (wrench.torque_B - x.w_B.cross(Jw));
  return r;
}

RigidBodyState RigidBody::advanced(const RigidBodyState& x, const RigidBodyRate& k, double h) {
  RigidBodyState y;
  y.p_W = x.p_W + h * k.dp;
  y.v_W = x.v_W + h * k.dv;
  y.q_WB.coeffs() = x.q_WB.coeffs() + h * k.dq;
  y.q_WB.normalize();  // stage attitudes are used as rotations
  y.w_B = x.w_B + h * k.dw;
  return y;
}

void RigidBody::combine(const RigidBodyState& x0, const RigidBodyRate& k1, const RigidBodyRate& k2,
                        const RigidBodyRate& k3, const RigidBodyRate& k4, double dt) {
  const double s = dt / 6.0;
  x_.p_W = x0.p_W + s * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  x_.v_W = x0.v_W + s * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  x_.q_WB.coeffs() = x0.q_WB.coeffs() + s * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
  x_.q_WB.normalize();
  x_.w_B = x0.w_B + s * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw);
}

double RigidBody::kinetic_energy() const {
  return 0.5 * props_.mass_kg * x_.v_W.squaredNorm() + 0.5 * x_.w_B.dot(props_.inertia_B * x_.w_B);
}

Eigen::Vector3d RigidBody::angular_momentum_W() const {
  return x_.q_WB * (props_.inertia_B * x_.w_B);
}

}  // namespace rappids
