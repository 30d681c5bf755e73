#include "bench/harness/episode.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <sstream>

#include <Eigen/Geometry>

#include "bench/harness/thread_clock.hpp"
#include "planners/planner.hpp"
#include "planners/utility.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

constexpr double kGravity = 9.81;
const Eigen::Vector3d kGravity_W(0.0, 0.0, -kGravity);

/// The trajectory being tracked: a body reference in W, started at t0.
/// `cam_offset_W` = R_WB p_BC at planning time: the planner's trajectory is
/// the camera's, the body follows it offset by this constant.
struct Tracked {
  Trajectory body_W;
  double t0 = 0;
  Eigen::Vector3d cam_offset_W = Eigen::Vector3d::Zero();
};

/// A rendered image waiting for its latency to pass.
struct PendingFrame {
  double ready_t = 0;
  DepthImage image;
};

Eigen::Isometry3d pose_of(const RigidBodyState& s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = s.q_WB.normalized().toRotationMatrix();
  X.translation() = s.p_W;
  return X;
}

/// Adds the thread CPU time of its scope to *sink (no-op for nullptr).
class StageTimer {
 public:
  explicit StageTimer(double* sink) : sink_(sink), t0_(sink ? thread_cpu_seconds() : 0.0) {}
  ~StageTimer() {
    if (sink_) *sink_ += thread_cpu_seconds() - t0_;
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double* sink_;
  double t0_;
};

bool finite(const RigidBodyState& s) {
  return s.p_W.allFinite() && s.v_W.allFinite() && s.q_WB.coeffs().allFinite() && s.w_B.allFinite();
}

class EpisodeLoop {
 public:
  EpisodeLoop(const World& world, const EpisodeConfig& config, const EpisodeIdentity& id,
              const StrategyRegistry& registry, const EpisodeOptions& options)
      : world_(world), cfg_(config), set_(config.settings), options_(options),
        goal_W_(world.forest().goal), yaw_policy_(config.yaw, goal_W_), camera_(config.camera),
        vehicle_(config.vehicle, derive_seed({id.episode_seed, 1}), initial_state(world, config)) {
    if (!options.scripted_W) {
      planner_ = std::make_unique<Planner>(config.planner, registry);
      tail_utility_ = registry.make_utility(config.planner.utility, config.planner.utility_params);
    } else {
      tracked_ = Tracked{*options.scripted_W, 0.0, Eigen::Vector3d::Zero()};
    }
    hold_W_ = vehicle_.truth().p_W;
    rec_.suite = id.suite;
    rec_.variant = id.variant;
    rec_.scene_set = id.scene_set;
    rec_.scene_seed = id.scene_seed;
    rec_.episode = id.episode;
    rec_.episode_seed = id.episode_seed;
    seed_ = id.episode_seed;
    stages_ = options.stage_times;
  }

  EpisodeOutput run() {
    const double dt_c = 1.0 / set_.control_rate_hz;
    const double frame_period = 1.0 / set_.camera_rate_hz;
    const auto steps = static_cast<long>(std::llround(set_.time_limit_s * set_.control_rate_hz));
    double next_frame_t = 0.0;
    std::uint64_t frame_index = 0;
    std::optional<EpisodeEnd> end;
    double end_t = 0;
    for (long k = 0; k <= steps && !end; ++k) {
      const double t = static_cast<double>(k) * dt_c;
      // 1. Camera.
      if (t + 1e-9 >= next_frame_t) {
        const StageTimer timer(stages_ ? &stages_->render_s : nullptr);
        if (stages_) ++stages_->frames;
        next_frame_t += frame_period;
        PendingFrame f;
        f.ready_t = t + set_.camera_latency_s;
        camera_.render(world_.scene, pose_of(vehicle_.truth()),
                       derive_seed({seed_, purpose(SeedPurpose::kDepthNoise), frame_index}), f.image);
        pending_.push_back(std::move(f));
        ++frame_index;
      }
      // 2. Plan on the newest image that is ready.
      std::optional<DepthImage> ready;
      while (!pending_.empty() && pending_.front().ready_t <= t + 1e-9) {
        ready = std::move(pending_.front().image);
        pending_.pop_front();
      }
      if (ready) {
        const StageTimer timer(stages_ ? &stages_->plan_s : nullptr);
        frame(t, *ready, frame_index);
      }
      // 3. Control.
      const ControlReference ref = reference(t);
      {
        const StageTimer timer(stages_ ? &stages_->control_s : nullptr);
        if (stages_) ++stages_->control_steps;
        vehicle_.step_control(ref, t);
      }
      const double err = (ref.p_W - vehicle_.truth().p_W).norm();
      track_err_sum_ += err;
      track_err_max_ = std::max(track_err_max_, err);
      ++track_err_n_;
      jerk_sq_ += ref.j_W.squaredNorm() * dt_c;
      // 4. Physics, with ground truth after every step.
      const int substeps = std::max(1, static_cast<int>(std::lround(dt_c / vehicle_.config().physics_dt_s)));
      const double h = dt_c / substeps;
      for (int s = 0; s < substeps && !end; ++s) {
        const Eigen::Vector3d p_prev = vehicle_.truth().p_W;
        const double t_prev = vehicle_.time();
        {
          const StageTimer timer(stages_ ? &stages_->physics_s : nullptr);
          vehicle_.step_physics(h);
        }
        const StageTimer gt_timer(stages_ ? &stages_->ground_truth_s : nullptr);
        const RigidBodyState& x = vehicle_.truth();
        if (!finite(x) || diverged(x)) {
          end = EpisodeEnd::kDiverged;
          end_t = vehicle_.time();
          rec_.end_message = !finite(x) ? "non-finite state" : "left the flight envelope";
          break;
        }
        path_length_ += (x.p_W - p_prev).norm();
        const double speed = x.v_W.norm();
        max_speed_ = std::max(max_speed_, speed);
        max_abs_v_ = max_abs_v_.cwiseMax(x.v_W.cwiseAbs());
        if (options_.record_path) path_.push_back({vehicle_.time(), x.p_W});
        min_clearance_ = std::min(min_clearance_, world_.truth.clearance_to_trees(x.p_W));
        if (auto s_hit = world_.truth.first_contact_segment(p_prev, x.p_W, set_.physical_radius_m)) {
          end = EpisodeEnd::kCollision;
          end_t = t_prev + *s_hit * (vehicle_.time() - t_prev);
          std::ostringstream msg;
          const Eigen::Vector3d p_hit = p_prev + *s_hit * (x.p_W - p_prev);
          const NearestSurface ns = world_.truth.nearest(p_hit);
          msg << "contact at (" << p_hit.x() << ", " << p_hit.y() << ", " << p_hit.z() << ") with "
              << (ns.kind == SurfaceKind::kGround ? "the ground"
                  : ns.kind == SurfaceKind::kSphere ? "a bush"
                                                    : "a tree");
          rec_.end_message = msg.str();
        }
      }
      if (end) break;
      // 5. Goal.
      const RigidBodyState& x = vehicle_.truth();
      const double d_goal = (x.p_W - goal_W_).norm();
      if (d_goal <= set_.goal_tolerance_m && std::isnan(first_in_goal_t_)) first_in_goal_t_ = vehicle_.time();
      if (d_goal <= set_.goal_tolerance_m && x.v_W.norm() < set_.goal_speed_mps) {
        end = EpisodeEnd::kReached;
        end_t = vehicle_.time();
      }
    }
    if (!end) {
      end = EpisodeEnd::kTimeout;
      end_t = vehicle_.time();
    }
    finish(*end, end_t);
    EpisodeOutput out;
    out.record = std::move(rec_);
    out.path = std::move(path_);
    return out;
  }

 private:
  static RigidBodyState initial_state(const World& world, const EpisodeConfig& config) {
    RigidBodyState s;
    s.p_W = world.forest().start;
    YawPolicy yaw(config.yaw, world.forest().goal);
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw.desired_yaw(s.p_W), Eigen::Vector3d::UnitZ()));
    return s;
  }

  bool diverged(const RigidBodyState& x) const {
    const Eigen::Vector3d z_B = x.q_WB.normalized() * Eigen::Vector3d::UnitZ();
    if (z_B.z() < 0.0) return true;  // flipped
    const Forest& f = world_.forest();
    const double m = set_.bounds_margin_m;
    if (x.p_W.x() < f.area_min.x() - m || x.p_W.x() > f.area_max.x() + m) return true;
    if (x.p_W.y() < f.area_min.y() - m || x.p_W.y() > f.area_max.y() + m) return true;
    const double ground = f.ground.height(x.p_W.x(), x.p_W.y());
    return x.p_W.z() < ground - 1.0 || x.p_W.z() > ground + m;
  }

  /// The reference at time t: the tracked trajectory, or a hover hold.
  ControlReference reference(double t) {
    ControlReference ref;
    if (tracked_) {
      const double tau = t - tracked_->t0;
      const Trajectory& tr = tracked_->body_W;
      if (tau < tr.duration()) {
        ref.p_W = tr.position(tau);
        ref.v_W = tr.velocity(tau);
        ref.a_W = tr.acceleration(tau);
        ref.j_W = tr.jerk(tau);
      } else {
        ref.p_W = tr.position(tr.duration());  // at rest at its end
      }
    } else {
      ref.p_W = hold_W_;
    }
    ref.yaw = yaw_policy_.desired_yaw(vehicle_.estimate().p_W);
    return ref;
  }

  bool tracking_active(double t) const { return tracked_ && t - tracked_->t0 < tracked_->body_W.duration(); }

  /// One depth frame: plan (unless near the goal or scripted) and record.
  void frame(double t, const DepthImage& image, std::uint64_t frame_index) {
    FrameRecord fr;
    fr.t_s = t;
    const RigidBodyState& truth = vehicle_.truth();
    const RigidBodyState& est = vehicle_.estimate();
    fr.p_WB_true = truth.p_W;
    fr.v_WB_true = truth.v_W;
    fr.p_WB_est = est.p_W;
    fr.v_WB_est = est.v_W;
    fr.clearance_m = world_.truth.clearance_to_trees(truth.p_W);
    fr.battery_V = vehicle_.battery_voltage();
    fr.k_V = vehicle_.k_V();
    fr.k_M = vehicle_.k_M();
    const bool near_goal = (est.p_W - goal_W_).norm() <= set_.stop_planning_radius_m;
    if (planner_ && !near_goal) plan(t, image, frame_index, fr);
    if (set_.record_frames) rec_.frames.push_back(fr);
    else {  // keep the totals the record summarises
      rec_.status_totals += fr.status;
      if (fr.planned) latencies_.push_back(fr);
    }
  }

  void plan(double t, const DepthImage& image, std::uint64_t frame_index, FrameRecord& fr) {
    const RigidBodyState& est = vehicle_.estimate();
    const Eigen::Isometry3d X_WB = pose_of(est);
    const Eigen::Isometry3d X_WC = camera_.camera_pose(X_WB);
    const Eigen::Matrix3d R_WC = X_WC.linear();
    const Eigen::Matrix3d R_CW = R_WC.transpose();
    const Eigen::Vector3d p_WC = X_WC.translation();

    PlannerInput in;
    in.depth = &image;
    in.intrinsics = cfg_.camera.intrinsics;
    in.v0_C = R_CW * est.v_W;
    in.a0_C = R_CW * vehicle_.planner_a0();
    in.goal_C = R_CW * (goal_W_ - p_WC);
    in.gravity_C = R_CW * kGravity_W;
    in.R_WC = R_WC;
    in.seed = derive_seed({seed_, purpose(SeedPurpose::kPlannerSampling), frame_index});
    if (tracking_active(t) && tracked_->body_W.duration() - (t - tracked_->t0) >= set_.min_tail_time_s) {
      // The remaining part of the current trajectory, as the camera would fly it, in C.
      const Trajectory tail_W = tracked_->body_W.tail_from(t - tracked_->t0);
      const Trajectory tail_C = tail_W.transformed(R_CW, R_CW * (tracked_->cam_offset_W - p_WC));
      Candidate c;
      c.pT_C = tail_C.position(tail_C.duration());
      c.T = tail_C.duration();
      tail_utility_->begin_frame(UtilityContext{in.goal_C});
      in.utility_to_beat = tail_utility_->evaluate(c, tail_utility_->needs_trajectory() ? &tail_C : nullptr);
    }

    const double cpu0 = thread_cpu_seconds(), wall0 = monotonic_seconds();
    const PlanResult r = planner_->plan(in);
    fr.latency_cpu_s = thread_cpu_seconds() - cpu0;
    fr.latency_wall_s = monotonic_seconds() - wall0;
    fr.planned = true;
    ++rec_.frames_planned;
    fr.candidates_sampled = static_cast<std::uint64_t>(r.candidates);
    const auto count = [&](CandidateStatus s) { return static_cast<std::uint64_t>(r.status_counts[static_cast<int>(s)]); };
    fr.status.higher_cost = count(CandidateStatus::kHigherCost);
    fr.status.input_infeasible = count(CandidateStatus::kInputInfeasible);
    fr.status.velocity_inadmissible = count(CandidateStatus::kVelocityInadmissible);
    fr.status.in_collision = count(CandidateStatus::kInCollision);
    fr.status.collision_free = count(CandidateStatus::kCollisionFree);
    fr.candidates_better = fr.status.collision_free;
    fr.pyramids_built = static_cast<std::uint64_t>(r.pyramids_built);
    if (r.found) {
      const Eigen::Vector3d cam_offset_W = X_WB.linear() * cfg_.camera.X_BC.translation();
      tracked_ = Tracked{r.trajectory.transformed(R_WC, p_WC - cam_offset_W), t, cam_offset_W};
      fr.switched = true;
      utility_sum_ += r.utility;
      ++utility_n_;
    } else if (!tracking_active(t)) {
      ++rec_.frames_without_trajectory;  // holding the last end point (or the start) at rest
    }
  }

  void finish(EpisodeEnd end, double end_t) {
    rec_.end = end;
    rec_.end_time_s = end_t;
    rec_.time_to_goal_s = end == EpisodeEnd::kReached ? first_in_goal_t_ : std::numeric_limits<double>::quiet_NaN();
    rec_.path_length_m = path_length_;
    rec_.mean_speed_mps = end_t > 0 ? path_length_ / end_t : 0.0;
    rec_.max_speed_mps = max_speed_;
    rec_.max_abs_v_W = max_abs_v_;
    rec_.min_clearance_m = min_clearance_;
    rec_.tracking_error_mean_m = track_err_n_ > 0 ? track_err_sum_ / track_err_n_ : 0.0;
    rec_.tracking_error_max_m = track_err_max_;
    rec_.squared_jerk_integral = jerk_sq_;
    rec_.mean_utility = utility_n_ > 0 ? utility_sum_ / utility_n_ : std::numeric_limits<double>::quiet_NaN();
    if (set_.record_frames) {
      rec_.status_totals = sum_status(rec_.frames);
      rec_.latency_cpu_s = summarize_latency(rec_.frames);
    } else {
      rec_.latency_cpu_s = summarize_latency(latencies_);
    }
  }

  const World& world_;
  const EpisodeConfig& cfg_;
  const EpisodeSettings& set_;
  const EpisodeOptions& options_;
  Eigen::Vector3d goal_W_;
  YawPolicy yaw_policy_;
  DepthCamera camera_;
  Vehicle vehicle_;
  std::unique_ptr<Planner> planner_;
  std::unique_ptr<Utility> tail_utility_;
  std::optional<Tracked> tracked_;
  Eigen::Vector3d hold_W_ = Eigen::Vector3d::Zero();
  std::deque<PendingFrame> pending_;
  std::uint64_t seed_ = 0;
  EpisodeStageTimes* stages_ = nullptr;

  EpisodeRecord rec_;
  std::vector<PathSample> path_;
  std::vector<FrameRecord> latencies_;  // planned frames, when frames are not recorded
  double path_length_ = 0, max_speed_ = 0, min_clearance_ = std::numeric_limits<double>::infinity();
  Eigen::Vector3d max_abs_v_ = Eigen::Vector3d::Zero();
  double track_err_sum_ = 0, track_err_max_ = 0, jerk_sq_ = 0, utility_sum_ = 0;
  long track_err_n_ = 0, utility_n_ = 0;
  double first_in_goal_t_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace

EpisodeOutput run_episode(const World& world, const EpisodeConfig& config, const EpisodeIdentity& id,
                          const StrategyRegistry& registry, const EpisodeOptions& options) {
  config.validate();
  EpisodeLoop loop(world, config, id, registry, options);
  return loop.run();
}

}  // namespace rappids
