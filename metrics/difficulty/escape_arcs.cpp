#include "metrics/difficulty/escape_arcs.hpp"

#include <algorithm>
#include <cmath>

#include "scenes/check.hpp"

namespace rappids {

void EscapeArcSpec::validate() const {
  check::positive("EscapeArcSpec.tan_half_h", tan_half_h);
  if (!(margin >= 0.0 && margin < 0.5)) check::fail("EscapeArcSpec.margin", "must be in [0, 0.5)", margin);
  if (headings < 1) check::fail("EscapeArcSpec.headings", "must be >= 1", headings);
  if (curvatures < 1 || curvatures % 2 == 0) check::fail("EscapeArcSpec.curvatures", "must be odd and >= 1", curvatures);
  check::non_negative("EscapeArcSpec.max_curvature", max_curvature);
  check::positive("EscapeArcSpec.length", length);
  check::positive("EscapeArcSpec.radius", radius);
}

Eigen::Vector3d arc_point(const Eigen::Vector3d& p, const Eigen::Vector3d& h, double k, double s) {
  const Eigen::Vector3d n(-h.y(), h.x(), 0.0);  // left of the heading
  if (std::abs(k * s) < 1e-9) return p + s * h + 0.5 * k * s * s * n;
  return p + (std::sin(k * s) / k) * h + ((1.0 - std::cos(k * s)) / k) * n;
}

bool arc_clear(const GroundTruth& truth, const Eigen::Vector3d& p, const Eigen::Vector3d& h, double k,
               double length, double radius) {
  // Sphere tracing in arc length: a point moves at most as far as the arc
  // length it advances, and the clearance is 1-Lipschitz.
  constexpr double kContact = 1e-3;
  double s = 0.0;
  for (int guard = 0; guard < 1000000; ++guard) {
    const double gap = truth.clearance_to_trees(arc_point(p, h, k, s)) - radius;
    if (gap < kContact) return false;
    if (s >= length) return true;
    s = std::min(length, s + gap);
  }
  return false;
}

double escape_share(const GroundTruth& truth, const Eigen::Vector3d& p, const Eigen::Vector3d& forward,
                    const EscapeArcSpec& spec) {
  spec.validate();
  const double half = std::atan((1.0 - 2.0 * spec.margin) * spec.tan_half_h);
  int clear = 0;
  for (int i = 0; i < spec.headings; ++i) {
    const double psi = spec.headings == 1 ? 0.0 : half * (2.0 * i / (spec.headings - 1) - 1.0);
    const Eigen::Vector3d h(std::cos(psi) * forward.x() - std::sin(psi) * forward.y(),
                            std::sin(psi) * forward.x() + std::cos(psi) * forward.y(), 0.0);
    for (int j = 0; j < spec.curvatures; ++j) {
      const double k = spec.curvatures == 1 ? 0.0 : spec.max_curvature * (2.0 * j / (spec.curvatures - 1) - 1.0);
      clear += arc_clear(truth, p, h, k, spec.length, spec.radius) ? 1 : 0;
    }
  }
  return static_cast<double>(clear) / (spec.headings * spec.curvatures);
}

}  // namespace rappids
