#pragma once
// Conservative advancement for the per-substep ground-truth queries.
//
// Clearance is 1-Lipschitz: with clearance c at an anchor point q (an exact
// query), every point x has clearance(x) >= c - |x - q|. So a query whose
// result is already decided by that bound need not be made:
//  - ContactMonitor: the collision check of a straight substep p0 -> p1
//    (GroundTruth::first_contact_segment) can only find a contact where
//    clearance < radius + 1 mm; if c - max(|p0 - q|, |p1 - q|) >= radius +
//    1 mm + margin, no point of the segment is that close and the check
//    returns nullopt without a query.
//  - MinClearanceTracker: min over substep end points of clearance_to_trees
//    changes only where clearance_to_trees < the current minimum; if
//    c - |p - q| > minimum + margin, the point cannot lower it.
// Results are exactly those of querying every substep (the margin, 1e-9 m,
// covers the queries' rounding); bench/test/test_contact_monitor.cpp
// compares both on random flights. A query that is made moves the anchor.
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "scenes/ground_truth.hpp"

namespace rappids {

class ContactMonitor {
 public:
  /// `truth` must outlive this object.
  explicit ContactMonitor(const GroundTruth& truth) : truth_(truth) {}

  /// Same as truth.first_contact_segment(p0, p1, radius): the fraction of
  /// the way at first contact, or nullopt.
  std::optional<double> first_contact_segment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius);

  /// Segments checked by a query (each also re-anchors with one clearance
  /// query unless it found a contact) and segments decided by the bound.
  long long queries() const { return queries_; }
  long long skipped() const { return skipped_; }

 private:
  const GroundTruth& truth_;
  bool anchored_ = false;
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();
  double anchor_clearance_ = 0;  // truth.clearance(anchor_)
  long long queries_ = 0, skipped_ = 0;
};

class MinClearanceTracker {
 public:
  /// `truth` must outlive this object.
  explicit MinClearanceTracker(const GroundTruth& truth) : truth_(truth) {}

  /// min_clearance = min(min_clearance, truth.clearance_to_trees(p)).
  void add(const Eigen::Vector3d& p);
  /// The minimum so far [m]; +infinity before the first add() (or in a
  /// forest without shapes).
  double min_clearance() const { return min_; }

  long long queries() const { return queries_; }
  long long skipped() const { return skipped_; }

 private:
  const GroundTruth& truth_;
  double min_ = std::numeric_limits<double>::infinity();
  bool anchored_ = false;
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();
  double anchor_clearance_ = 0;  // truth.clearance_to_trees(anchor_)
  long long queries_ = 0, skipped_ = 0;
};

}  // namespace rappids
