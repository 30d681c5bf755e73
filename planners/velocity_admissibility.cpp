#include "planners/velocity_admissibility.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "planners/polynomial_roots.hpp"
#include "scenes/check.hpp"

namespace rappids {

void VelocityLimit::validate() const {
  check::positive("VelocityLimit.v_max", v_max);
}

namespace {

/// max |v(t)| on [0, T] for one axis with position coefficients c (ascending).
double max_abs_velocity_axis(const std::array<double, 6>& c, double T) {
  auto v = [&c](double t) {
    return (((5.0 * c[5] * t + 4.0 * c[4]) * t + 3.0 * c[3]) * t + 2.0 * c[2]) * t + c[1];
  };
  double m = std::fmax(std::fabs(v(0.0)), std::fabs(v(T)));
  double roots[3];
  // a(t) = 20 c5 t^3 + 12 c4 t^2 + 6 c3 t + 2 c2
  const int n = solve_cubic(20.0 * c[5], 12.0 * c[4], 6.0 * c[3], 2.0 * c[2], roots);
  for (int k = 0; k < n; ++k) {
    if (roots[k] > 0.0 && roots[k] < T) m = std::fmax(m, std::fabs(v(roots[k])));
  }
  return m;
}

}  // namespace

bool velocity_admissible(const Trajectory& traj, const VelocityLimit& limit) {
  if (!limit.enabled) return true;
  for (int i = 0; i < 3; ++i) {
    if (max_abs_velocity_axis(traj.coeffs(i), traj.duration()) > limit.v_max) return false;
  }
  return true;
}

Eigen::Vector3d max_abs_axis_velocity(const Trajectory& traj) {
  Eigen::Vector3d m;
  for (int i = 0; i < 3; ++i) m[i] = max_abs_velocity_axis(traj.coeffs(i), traj.duration());
  return m;
}

}  // namespace rappids
