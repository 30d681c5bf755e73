#pragma once
// What the planner did on one frame, counted by kind of operation: the
// input of the compute-cost model (planners/cost_model.hpp), which turns
// the counts into modelled seconds on a platform. The counts depend only on
// the planner's input, never on timing, so a budget or a latency in
// modelled time is deterministic. Header-only, no dependencies (target
// rappids_plan_stats), like candidate_status.hpp.
#include <array>
#include <cstdint>
#include <string_view>

namespace rappids {

/// The kinds of operation counted. Each costs about the same every time
/// on a given machine; the profile gives seconds per one.
enum class CostKind : int {
  kFrame = 0,            ///< one plan() call (set-up, sampler and utility frame set-up)
  kImagePixel,           ///< a pixel of the frame's image at set-up (checker reset)
  kCandidateSampled,     ///< a candidate drawn and its utility evaluated
  kTrajectoryBuilt,      ///< a candidate's trajectory constructed
  kFeasibilityCheck,     ///< an input-feasibility check (thrust, body rate, tilt)
  kVelocityCheck,        ///< a velocity-admissibility check (with its rotation into W)
  kCollisionCheck,       ///< a collision check (its depth-monotonic split)
  kCollisionSection,     ///< a depth-monotonic section checked against pyramids
  kCollisionStep,        ///< a pyramid lookup and the certification of a section part
  kPyramidLookupItem,    ///< a pyramid of an index cell tested for containment
  kInflation,            ///< a pyramid inflation attempt (its fixed part)
  kInflationLine,        ///< image rows + columns swept per inflation (band limits)
  kBlockPixel,           ///< a pixel reduced into block minima (once per frame that inflates)
  kGrowPixel,            ///< a pixel read while growing an inflation rectangle
  kScanBlock,            ///< a block tested while shrinking (not cleared by its minimum)
  kScanPixel,            ///< a pixel of a block scanned while shrinking
  kConstrainedPixel,     ///< an obstacle pixel that constrained the faces
  kFeasibilitySection,   ///< a section the input-feasibility recursion bounded (the recursion is most
                         ///< of a check's cost; a frame's mean is 6 to 22 sections per check, p10-p90)
};
inline constexpr int kNumCostKinds = 18;

/// The names in profiles and records ("frame", "image_pixel", ...).
constexpr std::string_view to_string(CostKind k) {
  switch (k) {
    case CostKind::kFrame: return "frame";
    case CostKind::kImagePixel: return "image_pixel";
    case CostKind::kCandidateSampled: return "candidate_sampled";
    case CostKind::kTrajectoryBuilt: return "trajectory_built";
    case CostKind::kFeasibilityCheck: return "feasibility_check";
    case CostKind::kVelocityCheck: return "velocity_check";
    case CostKind::kCollisionCheck: return "collision_check";
    case CostKind::kCollisionSection: return "collision_section";
    case CostKind::kCollisionStep: return "collision_step";
    case CostKind::kPyramidLookupItem: return "pyramid_lookup_item";
    case CostKind::kInflation: return "inflation";
    case CostKind::kInflationLine: return "inflation_line";
    case CostKind::kBlockPixel: return "block_pixel";
    case CostKind::kGrowPixel: return "grow_pixel";
    case CostKind::kScanBlock: return "scan_block";
    case CostKind::kScanPixel: return "scan_pixel";
    case CostKind::kConstrainedPixel: return "constrained_pixel";
    case CostKind::kFeasibilitySection: return "feasibility_section";
  }
  return "unknown";
}

constexpr CostKind cost_kind(int i) { return static_cast<CostKind>(i); }

/// Operation counts of one frame (or a sum of frames).
struct PlanCostCounts {
  std::array<std::uint64_t, kNumCostKinds> n{};

  constexpr std::uint64_t& operator[](CostKind k) { return n[static_cast<std::size_t>(k)]; }
  constexpr std::uint64_t operator[](CostKind k) const { return n[static_cast<std::size_t>(k)]; }
  constexpr PlanCostCounts& operator+=(const PlanCostCounts& o) {
    for (std::size_t i = 0; i < n.size(); ++i) n[i] += o.n[i];
    return *this;
  }
  friend constexpr PlanCostCounts operator+(PlanCostCounts a, const PlanCostCounts& b) { return a += b; }
  bool operator==(const PlanCostCounts&) const = default;
};

}  // namespace rappids
