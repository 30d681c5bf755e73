#include "bench/sim/mixer.hpp"

#include <algorithm>
#include <stdexcept>

#include <Eigen/LU>

namespace rappids {

namespace {

// Largest s in [0, 1] with lo <= base + s d <= hi (base assumed within).
double max_scale(const Eigen::Vector4d& base, const Eigen::Vector4d& d, double lo, double hi) {
  double s = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (d[i] > 0.0) s = std::min(s, (hi - base[i]) / d[i]);
    else if (d[i] < 0.0) s = std::min(s, (lo - base[i]) / d[i]);
  }
  return std::max(s, 0.0);
}

}  // namespace

Mixer::Mixer(const std::array<MotorMount, kMotorCount>& layout, double torque_coefficient_m) {
  for (int i = 0; i < kMotorCount; ++i) {
    const Eigen::Vector3d& p = layout[i].p_B;
    A_(0, i) = 1.0;
    A_(1, i) = p.y();   // (p x f e_z).x = p_y f
    A_(2, i) = -p.x();  // (p x f e_z).y = -p_x f
    A_(3, i) = layout[i].yaw_sign * torque_coefficient_m;
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(A_);
  if (!lu.isInvertible()) throw std::invalid_argument("Mixer: motor layout / torque coefficient give a singular allocation matrix");
  A_inv_ = lu.inverse();
}

MixerResult Mixer::allocate(double collective_N, const Eigen::Vector3d& torque_B, double f_lo, double f_hi) const {
  MixerResult r;
  const double c = std::clamp(collective_N, kMotorCount * f_lo, kMotorCount * f_hi);
  const Eigen::Vector4d base = A_inv_ * Eigen::Vector4d(c, 0.0, 0.0, 0.0);
  const Eigen::Vector4d d_rp = A_inv_ * Eigen::Vector4d(0.0, torque_B.x(), torque_B.y(), 0.0);
  const Eigen::Vector4d d_y = A_inv_ * Eigen::Vector4d(0.0, 0.0, 0.0, torque_B.z());
  r.roll_pitch_scale = max_scale(base, d_rp, f_lo, f_hi);
  const Eigen::Vector4d f1 = base + r.roll_pitch_scale * d_rp;
  r.yaw_scale = max_scale(f1, d_y, f_lo, f_hi);
  const Eigen::Vector4d f = f1 + r.yaw_scale * d_y;
  for (int i = 0; i < kMotorCount; ++i) r.thrusts[i] = std::clamp(f[i], f_lo, f_hi);  // rounding only
  return r;
}

}  // namespace rappids
