#include "bench/harness/episode_metrics.hpp"

#include <algorithm>

namespace rappids {

void EpisodeMetrics::on_frame(const FrameEvent& e) {
  const FrameRecord& fr = e.record;
  if (e.plan) {
    ++frames_planned_;
    if (e.plan->found()) {
      utility_sum_ += e.plan->utility;
      ++utility_n_;
    } else if (!e.tracking_active) {
      ++frames_without_trajectory_;  // holding the last end point (or the start) at rest
    }
    planner_stages_ += e.plan->times;
  }
  if (record_frames_) {
    frames_.push_back(fr);
  } else {  // keep the totals the record summarises
    status_totals_ += fr.status;
    if (fr.planned) frames_.push_back(fr);
  }
}

void EpisodeMetrics::on_control(const ControlEvent& e) {
  const double err = (e.reference.p_W - e.truth.p_W).norm();
  track_err_sum_ += err;
  track_err_max_ = std::max(track_err_max_, err);
  ++track_err_n_;
  jerk_sq_ += e.reference.j_W.squaredNorm() * control_dt_s_;
}

void EpisodeMetrics::on_physics_step(const PhysicsStepEvent& e) {
  const RigidBodyState& x = e.truth;
  path_length_ += (x.p_W - e.p_prev_W).norm();
  max_speed_ = std::max(max_speed_, x.v_W.norm());
  max_abs_v_ = max_abs_v_.cwiseMax(x.v_W.cwiseAbs());
  min_clearance_.add(x.p_W);
}

void EpisodeMetrics::fill(EpisodeRecord& rec, double end_t) {
  rec.path_length_m = path_length_;
  rec.mean_speed_mps = end_t > 0 ? path_length_ / end_t : 0.0;
  rec.max_speed_mps = max_speed_;
  rec.max_abs_v_W = max_abs_v_;
  rec.min_clearance_m = min_clearance_.min_clearance();
  rec.tracking_error_mean_m = track_err_n_ > 0 ? track_err_sum_ / track_err_n_ : 0.0;
  rec.tracking_error_max_m = track_err_max_;
  rec.squared_jerk_integral = jerk_sq_;
  rec.mean_utility = utility_n_ > 0 ? utility_sum_ / utility_n_ : EpisodeRecord::kNaN;
  rec.frames_planned = frames_planned_;
  rec.frames_without_trajectory = frames_without_trajectory_;
  rec.planner_stage_wall_s = planner_stages_;
  rec.status_totals = record_frames_ ? sum_status(frames_) : status_totals_;
  rec.latency_cpu_s = summarize_latency(frames_);
  if (record_frames_) rec.frames = std::move(frames_);
}

}  // namespace rappids
