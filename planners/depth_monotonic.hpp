#pragma once
// Depth-monotonic sections of a trajectory that starts at the camera origin,
// and the polynomial form the pyramid checks work on.
#include <array>

#include <Eigen/Core>

#include "planners/trajectory.hpp"

namespace rappids {

/// Break times 0 = b[0] < b[1] < ... < b[n-1] = T of the sections along
/// which the depth z(t) is monotonic: the roots of z'(t) (a quartic) in
/// (0, T). Returns n (2 to 6).
int depth_monotonic_breaks(const Trajectory& traj_C, std::array<double, 6>& breaks);

/// A piece of a trajectory with s(0) = 0, written as q(t) = s(t) / t (a
/// quartic per axis, so that n . q has the sign of n . s for t > 0) in
/// Bernstein form over a local parameter lambda in [0, 1] that runs from
/// t_from (lambda = 0) to t_to (lambda = 1); t_to may be below t_from.
struct SectionCurve {
  std::array<std::array<double, 5>, 3> b{};  ///< Bernstein coefficients per axis
  double t_from = 0.0, t_to = 0.0;

  /// Builds the curve of traj on [t_from, t_to] (either order).
  static SectionCurve make(const Trajectory& traj_C, double t_from, double t_to);
  /// Keeps the part lambda in [lambda, 1], re-parametrised to [0, 1].
  void keep_after(double lambda);
  double time_at(double lambda) const { return t_from + lambda * (t_to - t_from); }
};

/// Largest lambda_c in [0, 1] such that n . q(lambda) > 0 is certified on
/// [0, lambda_c] for every normal in `normals` (Bernstein coefficients
/// positive on sub-intervals found by bisection and Bezier clipping, down
/// to pieces of 2^-max_depth).
/// Certified means the curve is strictly on the inner side of every plane
/// there; lambda_c is a lower bound of the first exit. Returns 1 if the whole
/// piece is certified inside, 0 if not even lambda = 0 is.
double certified_inside_prefix(const SectionCurve& curve,
                               const std::array<Eigen::Vector3d, 4>& normals, int max_depth = 16);

}  // namespace rappids
