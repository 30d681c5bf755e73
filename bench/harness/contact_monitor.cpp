#include "bench/harness/contact_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace rappids {
namespace {
constexpr double kContactTolerance = 1e-3;  // [m], GroundTruth::first_contact's
constexpr double kMargin = 1e-9;            // [m], covers the queries' rounding
}  // namespace

std::optional<double> ContactMonitor::first_contact_segment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                                            double radius) {
  if (anchored_ && p0.allFinite() && p1.allFinite()) {
    const double reach = std::max((p0 - anchor_).norm(), (p1 - anchor_).norm());
    if (anchor_clearance_ - reach >= radius + kContactTolerance + kMargin) {
      ++skipped_;
      return std::nullopt;
    }
  }
  const std::optional<double> hit = truth_.first_contact_segment(p0, p1, radius);
  ++queries_;
  if (!hit) {  // re-anchor at the end of the way
    anchor_ = p1;
    anchor_clearance_ = truth_.clearance(p1);
    anchored_ = std::isfinite(anchor_clearance_);
  }
  return hit;
}

void MinClearanceTracker::add(const Eigen::Vector3d& p) {
  if (anchored_ && p.allFinite() && anchor_clearance_ - (p - anchor_).norm() > min_ + kMargin) {
    ++skipped_;
    return;
  }
  const double c = truth_.clearance_to_trees(p);
  ++queries_;
  min_ = std::min(min_, c);
  anchor_ = p;
  anchor_clearance_ = c;
  anchored_ = std::isfinite(c);
}

}  // namespace rappids
