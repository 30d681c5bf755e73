#pragma once
// The one definition of how a candidate trajectory ends in the planner's
// check cascade (Algorithm 1 of the paper) and of the counts per outcome,
// shared by the planner (which counts) and the records (which store and
// summarise). Header-only, no dependencies: metrics/ uses it without
// linking the planner (target rappids_plan_stats).
#include <array>
#include <cstdint>
#include <string_view>

namespace rappids {

/// How each candidate ended (exactly one each), in the order of the checks.
enum class CandidateStatus : int {
  kHigherCost = 0,            ///< utility not better than the best so far / utility_to_beat
  kInputInfeasible = 1,       ///< thrust or body rate out of limits (or indeterminable)
  kVelocityInadmissible = 2,  ///< a world-axis speed above v_max
  kInCollision = 3,           ///< the pyramid collision check failed
  kCollisionFree = 4,         ///< passed everything and became the best so far
};
inline constexpr int kNumCandidateStatuses = 5;
inline constexpr std::array<CandidateStatus, kNumCandidateStatuses> kAllCandidateStatuses = {
    CandidateStatus::kHigherCost, CandidateStatus::kInputInfeasible, CandidateStatus::kVelocityInadmissible,
    CandidateStatus::kInCollision, CandidateStatus::kCollisionFree};

/// "higher_cost", "input_infeasible", "velocity_inadmissible",
/// "in_collision", "collision_free": the names in records, CSV columns and
/// tables.
constexpr std::string_view to_string(CandidateStatus s) {
  switch (s) {
    case CandidateStatus::kHigherCost: return "higher_cost";
    case CandidateStatus::kInputInfeasible: return "input_infeasible";
    case CandidateStatus::kVelocityInadmissible: return "velocity_inadmissible";
    case CandidateStatus::kInCollision: return "in_collision";
    case CandidateStatus::kCollisionFree: return "collision_free";
  }
  return "unknown";
}

/// Candidate counts per outcome (each evaluated candidate ends in exactly
/// one). Named fields for readers; operator[] for code that loops over
/// kAllCandidateStatuses.
struct StatusCounts {
  std::uint64_t higher_cost = 0;            ///< rejected: cost bound not better than the best
  std::uint64_t input_infeasible = 0;       ///< rejected: thrust / body-rate limits
  std::uint64_t velocity_inadmissible = 0;  ///< rejected: speed limit
  std::uint64_t in_collision = 0;           ///< rejected: pyramid collision check failed
  std::uint64_t collision_free = 0;         ///< accepted as the new best

  constexpr std::uint64_t& operator[](CandidateStatus s) {
    switch (s) {
      case CandidateStatus::kHigherCost: return higher_cost;
      case CandidateStatus::kInputInfeasible: return input_infeasible;
      case CandidateStatus::kVelocityInadmissible: return velocity_inadmissible;
      case CandidateStatus::kInCollision: return in_collision;
      case CandidateStatus::kCollisionFree: break;
    }
    return collision_free;
  }
  constexpr std::uint64_t operator[](CandidateStatus s) const { return const_cast<StatusCounts&>(*this)[s]; }
  constexpr std::uint64_t total() const {
    return higher_cost + input_infeasible + velocity_inadmissible + in_collision + collision_free;
  }
  constexpr StatusCounts& operator+=(const StatusCounts& o) {
    for (const CandidateStatus s : kAllCandidateStatuses) (*this)[s] += o[s];
    return *this;
  }
  bool operator==(const StatusCounts&) const = default;
};

/// Wall time per planner stage [s], per frame or summed over an episode.
/// Trajectory construction counts as feasibility; cost includes building
/// trajectories only for utilities that need them; pyramid_s is the part of
/// collision_s spent inflating pyramids.
struct PlannerStageTimes {
  double sampling_s = 0, cost_s = 0, feasibility_s = 0, velocity_s = 0, collision_s = 0, pyramid_s = 0;
  PlannerStageTimes& operator+=(const PlannerStageTimes& o) {
    sampling_s += o.sampling_s;
    cost_s += o.cost_s;
    feasibility_s += o.feasibility_s;
    velocity_s += o.velocity_s;
    collision_s += o.collision_s;
    pyramid_s += o.pyramid_s;
    return *this;
  }
};

}  // namespace rappids
