#pragma once
// The RAPPIDS planner for one depth frame (Algorithm 1 of the paper): sample
// candidates, keep the best one that passes, in this order, the cost,
// input-feasibility, velocity-admissibility and collision checks.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "planners/candidate_status.hpp"
#include "planners/collision_checker.hpp"
#include "planners/cost_counts.hpp"
#include "planners/cost_model.hpp"
#include "planners/input_feasibility.hpp"
#include "planners/sampler.hpp"
#include "planners/strategy_registry.hpp"
#include "planners/trajectory.hpp"
#include "planners/utility.hpp"
#include "planners/velocity_admissibility.hpp"
#include "scenes/camera_model.hpp"
#include "scenes/fields.hpp"

namespace rappids {

/// When the planner stops: after max_candidates candidates, when max_time_s
/// of wall time has passed, or when max_model_time_s of modelled time (on
/// PlannerConfig::platform, see cost_model.hpp) is spent, whichever comes
/// first; -1 disables a limit (not all three). Deterministic runs use the
/// count and the modelled time, never the wall time.
struct PlannerBudget {
  /// Most candidates per frame accepted (the paper samples 1000): a guard
  /// against typos such as 2e9.
  static constexpr int kMaxCandidates = 1'000'000;
  int max_candidates = 1000;
  double max_time_s = -1.0;        ///< [s] wall time
  double max_model_time_s = -1.0;  ///< [s] modelled time; needs PlannerConfig::platform

  /// What each field must be: the one list validate(), the suite parser
  /// (`planner` section) and run.json (`planner.budget`) use
  /// (scenes/fields.hpp).
  static constexpr auto field_table() {
    using B = PlannerBudget;
    using namespace fields;
    return std::array{
        integer("max_candidates", &B::max_candidates, closed(1, kMaxCandidates).or_off()).suite_key("candidates"),
        number("max_time_s", &B::max_time_s, positive().or_off(), "s"),
        // Written only when used, so that earlier suites' provenance stays as it was.
        number("max_model_time_s", &B::max_model_time_s, positive().or_off(), "s").written_unless_default(),
    };
  }
  /// The table's requirements, then: not all three -1.
  void validate() const;
};

struct PlannerConfig {
  /// Sampler (see the registry): the paper's FOV margin by default.
  std::string sampler = "fov-margin";
  StrategyParams sampler_params;  ///< empty: the sampler's defaults
  /// Utility: the paper's goal progress by default.
  std::string utility = "goal-progress";
  StrategyParams utility_params;
  InputLimits input_limits;         ///< mass-normalised thrust and body rate limits
  VelocityLimit velocity_limit;     ///< per world axis (the paper: 3 m/s)
  CollisionCheckerConfig collision;
  PlannerBudget budget;
  /// The platform whose cost profile gives the modelled time of each frame
  /// (PlanResult::model_time_s) and the budget's max_model_time_s; none:
  /// nothing is modelled (the counts are kept all the same).
  std::optional<PlatformProfile> platform;
  /// Measure per-stage wall times (costs a few clock reads per candidate
  /// that passes the cost check).
  bool measure_stage_times = true;
  /// Throws std::invalid_argument naming the first bad field (strategy names
  /// and parameters are checked when the planner is made).
  void validate() const;
};

/// One frame's input. The trajectory starts at p0 = origin of C.
struct PlannerInput {
  const DepthImage* depth = nullptr;  ///< must outlive plan()
  PinholeIntrinsics intrinsics;
  Eigen::Vector3d v0_C = Eigen::Vector3d::Zero();       ///< [m/s]
  Eigen::Vector3d a0_C = Eigen::Vector3d::Zero();       ///< [m/s^2]
  Eigen::Vector3d goal_C = Eigen::Vector3d::UnitZ();    ///< [m]
  Eigen::Vector3d gravity_C = Eigen::Vector3d(0.0, 9.81, 0.0);  ///< [m/s^2] gravity in C
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();   ///< rotates C vectors into W
  /// Utility of the remaining part of the trajectory being tracked (the
  /// "known" cost of Algorithm 1): a candidate must beat it.
  std::optional<double> utility_to_beat;
  std::uint64_t seed = 0;  ///< seeds the candidate sampling
};

/// How plan() ended.
enum class PlanExit {
  kFound,          ///< a candidate passed every check; the best one is returned
  kNothingPassed,  ///< the candidate budget was spent and none passed (see rejected_most())
  kOutOfTime,      ///< the time budget ran out before any candidate passed
};
/// "found", "nothing_passed", "out_of_time".
std::string_view to_string(PlanExit e);

struct PlanResult {
  PlanExit exit = PlanExit::kNothingPassed;
  bool found() const { return exit == PlanExit::kFound; }
  /// The time budget cut the search short (whether or not one was found).
  bool out_of_time = false;
  Trajectory trajectory;       ///< in C; valid iff found()
  double utility = 0.0;        ///< of trajectory; valid iff found()
  StatusCounts status;         ///< how the evaluated candidates ended
  int candidates = 0;          ///< evaluated (= status.total())
  int pyramids_built = 0;
  PlannerStageTimes times;     ///< wall time per stage (zero unless measure_stage_times)
  double total_time_s = 0.0;   ///< wall time of plan() [s]
  PlanCostCounts cost;         ///< operations done (cost_counts.hpp); deterministic
  /// Modelled time of `cost` on PlannerConfig::platform [s]; NaN without one.
  double model_time_s = std::numeric_limits<double>::quiet_NaN();
  /// Why nothing passed: the rejecting check that ended the most candidates
  /// (ties go to the earlier check); kCollisionFree if none was rejected.
  CandidateStatus rejected_most() const;
};

class Planner {
 public:
  /// Uses the built-in strategies.
  explicit Planner(const PlannerConfig& config);
  /// Strategies come from `registry` (only used while constructing).
  Planner(const PlannerConfig& config, const StrategyRegistry& registry);

  /// Plans for one frame. Allocation-free after the first frame of a given
  /// image size.
  PlanResult plan(const PlannerInput& input);

  const PlannerConfig& config() const { return cfg_; }
  const PyramidCollisionChecker& collision_checker() const { return checker_; }

 private:
  static constexpr int kBatch = 64;
  PlannerConfig cfg_;
  std::unique_ptr<Sampler> sampler_;
  std::unique_ptr<Utility> utility_;
  PyramidCollisionChecker checker_;
  std::array<Candidate, kBatch> cand_{};
  std::array<double, kBatch> util_{};
  std::array<Trajectory, kBatch> traj_{};
};

}  // namespace rappids
