#pragma once
// The per-episode quantities accumulated while an episode flies (path
// length, speeds, clearance, tracking error, jerk, utility, planner totals),
// as an observer of the loop; fill() writes them into the record at the end.
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "bench/harness/contact_monitor.hpp"
#include "bench/harness/episode_observer.hpp"
#include "metrics/records.hpp"
#include "scenes/ground_truth.hpp"

namespace rappids {

class EpisodeMetrics : public EpisodeObserver {
 public:
  /// `truth` answers the clearance queries (it must outlive this object);
  /// `control_dt_s` [s] is the control period (the jerk integral's step);
  /// with `record_frames` every frame record is kept, else only the totals
  /// the record summarises.
  EpisodeMetrics(const GroundTruth& truth, double control_dt_s, bool record_frames)
      : control_dt_s_(control_dt_s), record_frames_(record_frames), min_clearance_(truth) {}

  void on_frame(const FrameEvent& e) override;
  void on_control(const ControlEvent& e) override;
  void on_physics_step(const PhysicsStepEvent& e) override;

  /// Writes every accumulated field of `rec` (moving the frame records into
  /// it); `end_t` [s] is the episode's end time (for the mean speed).
  void fill(EpisodeRecord& rec, double end_t);

 private:
  double control_dt_s_;
  bool record_frames_;
  MinClearanceTracker min_clearance_;  // over the substeps' end points

  std::vector<FrameRecord> frames_;  // all frames, or the planned ones when frames are not recorded
  StatusCounts status_totals_;       // when frames are not recorded
  std::uint64_t frames_planned_ = 0, frames_without_trajectory_ = 0;
  PlannerStageTimes planner_stages_;
  double path_length_ = 0, max_speed_ = 0;
  Eigen::Vector3d max_abs_v_ = Eigen::Vector3d::Zero();
  double track_err_sum_ = 0, track_err_max_ = 0, jerk_sq_ = 0, utility_sum_ = 0;
  long track_err_n_ = 0, utility_n_ = 0;
};

}  // namespace rappids
