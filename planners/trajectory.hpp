#pragma once
// The RAPPIDS motion primitive: per axis a quintic from (p0, v0, a0) to rest
// at pT after T (v(T) = a(T) = 0), the minimum-jerk trajectory for those
// boundary conditions (Mueller, Hehn, D'Andrea, T-RO 2015).
//   s(t) = alpha/120 t^5 + beta/24 t^4 + gamma/6 t^3 + a0/2 t^2 + v0 t + p0
#include <array>

#include <Eigen/Core>

namespace rappids {

class Trajectory {
 public:
  Trajectory() = default;
  /// Closed-form primitive. Requires T > 0 (throws std::invalid_argument).
  Trajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& a0,
             const Eigen::Vector3d& pT, double T);

  double duration() const { return T_; }
  // Evaluation clamps t to [0, T] (so after T: position s(T), velocity and
  // acceleration ~0 by construction, jerk s'''(T) -- callers tracking past T
  // should drop the feed-forward themselves).
  Eigen::Vector3d position(double t) const;
  Eigen::Vector3d velocity(double t) const;
  Eigen::Vector3d acceleration(double t) const;
  Eigen::Vector3d jerk(double t) const;

  /// Integral over [0, T] of |jerk(t)|^2 [m^2/s^5].
  double jerk_cost() const;

  /// Power-basis coefficients of position on `axis`, ascending:
  /// s(t) = c[0] + c[1] t + ... + c[5] t^5.
  const std::array<double, 6>& coeffs(int axis) const { return c_[axis]; }

  /// The same motion expressed in another frame: p' = R p + t.
  Trajectory transformed(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) const;

  /// The remaining part from time t0: a trajectory of duration T - t0 whose
  /// time 0 is this one's t0 (requires 0 <= t0 < T).
  Trajectory tail_from(double t0) const;

 private:
  std::array<std::array<double, 6>, 3> c_{};
  double T_ = 0.0;
};

}  // namespace rappids
