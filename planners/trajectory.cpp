#include "planners/trajectory.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace rappids {
namespace {

// Horner evaluation of c[0] + c[1] t + ... + c[N-1] t^(N-1).
template <std::size_t N>
inline double horner(const std::array<double, N>& c, double t) {
  double r = c[N - 1];
  for (std::size_t k = N - 1; k-- > 0;) r = r * t + c[k];
  return r;
}

}  // namespace

Trajectory::Trajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                       const Eigen::Vector3d& a0, const Eigen::Vector3d& pT, double T) {
  if (!(T > 0.0) || !std::isfinite(T)) {
    throw std::invalid_argument("Trajectory: duration T must be finite and > 0, got " +
                                std::to_string(T));
  }
  T_ = T;
  const double T2 = T * T;
  const double T3 = T2 * T;
  const double T4 = T2 * T2;
  const double T5 = T4 * T;
  for (int i = 0; i < 3; ++i) {
    const double dp = pT[i] - p0[i] - v0[i] * T - 0.5 * a0[i] * T2;
    const double dv = -v0[i] - a0[i] * T;
    const double da = -a0[i];
    // [alpha beta gamma] = 1/T^5 [[720,-360T,60T^2],[-360T,168T^2,-24T^3],[60T^2,-24T^3,3T^4]] [dp dv da]
    const double alpha = (720.0 * dp - 360.0 * T * dv + 60.0 * T2 * da) / T5;
    const double beta = (-360.0 * T * dp + 168.0 * T2 * dv - 24.0 * T3 * da) / T5;
    const double gamma = (60.0 * T2 * dp - 24.0 * T3 * dv + 3.0 * T4 * da) / T5;
    auto& c = c_[i];
    c[0] = p0[i];
    c[1] = v0[i];
    c[2] = 0.5 * a0[i];
    c[3] = gamma / 6.0;
    c[4] = beta / 24.0;
    c[5] = alpha / 120.0;
  }
}

namespace {
// Evaluation time clamped to [0, T] (continuous at the ends, so that a time
// computed as t0 + (T - t0) that rounds past T still evaluates at T).
inline double clamp_time(double t, double T) { return t < 0.0 ? 0.0 : (t > T ? T : t); }
}  // namespace

Eigen::Vector3d Trajectory::position(double t) const {
  t = clamp_time(t, T_);
  return {horner(c_[0], t), horner(c_[1], t), horner(c_[2], t)};
}

Eigen::Vector3d Trajectory::velocity(double t) const {
  t = clamp_time(t, T_);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const auto& c = c_[i];
    v[i] = (((5.0 * c[5] * t + 4.0 * c[4]) * t + 3.0 * c[3]) * t + 2.0 * c[2]) * t + c[1];
  }
  return v;
}

Eigen::Vector3d Trajectory::acceleration(double t) const {
  t = clamp_time(t, T_);
  Eigen::Vector3d a;
  for (int i = 0; i < 3; ++i) {
    const auto& c = c_[i];
    a[i] = ((20.0 * c[5] * t + 12.0 * c[4]) * t + 6.0 * c[3]) * t + 2.0 * c[2];
  }
  return a;
}

Eigen::Vector3d Trajectory::jerk(double t) const {
  t = clamp_time(t, T_);
  Eigen::Vector3d j;
  for (int i = 0; i < 3; ++i) {
    const auto& c = c_[i];
    j[i] = (60.0 * c[5] * t + 24.0 * c[4]) * t + 6.0 * c[3];
  }
  return j;
}

double Trajectory::jerk_cost() const {
  // Per axis j(t) = q0 + q1 t + q2 t^2; integral of j^2 over [0, T]:
  // q0^2 T + q0 q1 T^2 + (q1^2 + 2 q0 q2) T^3 / 3 + q1 q2 T^4 / 2 + q2^2 T^5 / 5.
  const double T = T_;
  double cost = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double q0 = 6.0 * c_[i][3];
    const double q1 = 24.0 * c_[i][4];
    const double q2 = 60.0 * c_[i][5];
    cost += T * (q0 * q0 +
                 T * (q0 * q1 + T * ((q1 * q1 + 2.0 * q0 * q2) / 3.0 +
                                     T * (0.5 * q1 * q2 + T * (q2 * q2 / 5.0)))));
  }
  return cost;
}

Trajectory Trajectory::transformed(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) const {
  Trajectory out;
  out.T_ = T_;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d ck(c_[0][k], c_[1][k], c_[2][k]);
    Eigen::Vector3d rk = R * ck;
    if (k == 0) rk += t;
    for (int i = 0; i < 3; ++i) out.c_[i][k] = rk[i];
  }
  return out;
}

Trajectory Trajectory::tail_from(double t0) const {
  if (!(t0 >= 0.0 && t0 < T_)) {
    throw std::invalid_argument("Trajectory::tail_from: t0 must be in [0, T) with T = " +
                                check::number(T_) + ", got " + check::number(t0));
  }
  // Taylor shift: c'_k = sum_{j >= k} binom(j, k) c_j t0^(j - k), done as
  // repeated synthetic division by (t - t0) (exact in exact arithmetic).
  Trajectory out;
  out.T_ = T_ - t0;
  for (int i = 0; i < 3; ++i) {
    std::array<double, 6> c = c_[i];
    for (int k = 0; k < 6; ++k) {
      for (int j = 4; j >= k; --j) c[j] += t0 * c[j + 1];
    }
    out.c_[i] = c;
  }
  return out;
}

}  // namespace rappids
