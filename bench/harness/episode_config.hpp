#pragma once
// Everything one closed-loop episode needs besides the scene: the planner
// variant, the vehicle, the camera, and the episode's own settings.
#include <array>
#include <string>

#include "bench/sim/vehicle.hpp"
#include "bench/sim/yaw_policy.hpp"
#include "planners/planner.hpp"
#include "scenes/depth_camera.hpp"
#include "scenes/fields.hpp"

namespace rappids {

/// Whether the planner's own time delays its plans (docs/DESIGN.md, "The
/// closed loop"): kNone (the default, today's loop) switches at once; with
/// kModel the plan made from the image taken at t takes effect at t +
/// camera latency + the modelled planner time (PlanResult::model_time_s on
/// PlannerConfig::platform; deterministic), with kMeasured + the measured
/// planner thread CPU time (not deterministic). Meanwhile the vehicle tracks
/// the previous trajectory, and no new image is planned.
enum class PlannerLatencyMode { kNone, kModel, kMeasured };
/// Their names in suite files and run.json.
inline constexpr fields::Named<PlannerLatencyMode> kPlannerLatencyModeNames[] = {
    {PlannerLatencyMode::kNone, "none"}, {PlannerLatencyMode::kModel, "model"}, {PlannerLatencyMode::kMeasured, "measured"}};
/// "none", "model", "measured".
const char* to_string(PlannerLatencyMode m);
/// Throws std::invalid_argument listing the names.
PlannerLatencyMode planner_latency_mode_from_string(const std::string& s);

/// The flight task and its loop timing. Defaults: the paper's experiment
/// (docs/DESIGN.md section 7): start hovering at the forest's start (1 m above
/// the ground at the forest edge), goal 30 m ahead, planning radius 0.6 m in
/// the planner config, physical radius 0.3 m here.
/// What each field must be is its line of field_table(), the one list that
/// validate(), the suite parser (its `episode` section) and run.json's
/// resolved config are made from (scenes/fields.hpp).
struct EpisodeSettings {
  /// Longest simulated episode accepted (a guard against typos such as 1e7:
  /// an episode keeps one record per frame) [s].
  static constexpr double kMaxTimeLimitS = 3600.0;
  double time_limit_s = 40.0;          ///< simulated time before `timeout` [s]
  double camera_rate_hz = 30.0;        ///< depth frames per second (<= control rate) [Hz]
  double camera_latency_s = 0.0;       ///< image age when the planner gets it [s]
  double control_rate_hz = 100.0;      ///< control (and planning) rate, the paper's 100 Hz [Hz]
  double physical_radius_m = 0.3;      ///< collision radius against ground truth [m]
  double stop_planning_radius_m = 1.0; ///< planning stops within this distance of the goal [m]
  double goal_tolerance_m = 1.0;       ///< `reached`: within this distance of the goal ...
  double goal_speed_mps = 0.5;         ///< ... and slower than this [m/s]
  double min_tail_time_s = 0.1;        ///< a tail shorter than this no longer competes [s]
  double bounds_margin_m = 15.0;       ///< `diverged` beyond the forest area plus this [m]
  bool record_frames = true;           ///< keep the per-frame records
  PlannerLatencyMode planner_latency = PlannerLatencyMode::kNone;  ///< see PlannerLatencyMode

  static constexpr auto field_table() {
    using S = EpisodeSettings;
    using namespace fields;
    return std::array{
        number("time_limit_s", &S::time_limit_s, open_closed(0, kMaxTimeLimitS), "s"),
        number("camera_rate_hz", &S::camera_rate_hz, positive(), "Hz"),
        number("camera_latency_s", &S::camera_latency_s, closed_open(0, 1), "s"),
        number("control_rate_hz", &S::control_rate_hz, open_closed(0, 1000), "Hz"),
        number("physical_radius_m", &S::physical_radius_m, positive(), "m"),
        number("stop_planning_radius_m", &S::stop_planning_radius_m, non_negative(), "m"),
        number("goal_tolerance_m", &S::goal_tolerance_m, positive(), "m"),
        number("goal_speed_mps", &S::goal_speed_mps, positive(), "m/s"),
        number("min_tail_time_s", &S::min_tail_time_s, non_negative(), "s"),
        number("bounds_margin_m", &S::bounds_margin_m, positive(), "m"),
        flag("record_frames", &S::record_frames),
        // Written only when used, so that earlier suites' provenance stays as it was.
        choice<&S::planner_latency>("planner_latency", kPlannerLatencyModeNames).written_unless_default(),
    };
  }
  /// The table's requirements, then camera_rate_hz <= control_rate_hz.
  void validate() const;
};

struct EpisodeConfig {
  PlannerConfig planner;
  VehicleConfig vehicle;
  YawPolicyConfig yaw;
  DepthCameraSpec camera;
  EpisodeSettings settings;
  /// Every part's validate(), then: a latency model needs a platform; std::invalid_argument.
  void validate() const;
};

}  // namespace rappids
