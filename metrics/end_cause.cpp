#include "metrics/end_cause.hpp"

#include <cmath>
#include <stdexcept>

#include "metrics/records.hpp"
#include "scenes/check.hpp"

namespace rappids {
namespace {

struct CauseName {
  EndCause cause;
  std::string_view name;
  std::optional<EpisodeEnd> end;
};

constexpr CauseName kCauseNames[] = {
    {EndCause::kReached, "reached", EpisodeEnd::kReached},
    {EndCause::kNearUnchecked, "near-unchecked", EpisodeEnd::kCollision},
    {EndCause::kOutsideFov, "outside-fov", EpisodeEnd::kCollision},
    {EndCause::kOccluded, "occluded", EpisodeEnd::kCollision},
    {EndCause::kNeverObserved, "never-observed", EpisodeEnd::kCollision},
    {EndCause::kTracking, "tracking", EpisodeEnd::kCollision},
    {EndCause::kCheckerMiss, "checker-miss", EpisodeEnd::kCollision},
    {EndCause::kGround, "ground", EpisodeEnd::kCollision},
    {EndCause::kHolding, "holding", EpisodeEnd::kCollision},
    {EndCause::kUnexplained, "unexplained", EpisodeEnd::kCollision},
    {EndCause::kStuck, "stuck", EpisodeEnd::kTimeout},
    {EndCause::kLoitering, "loitering", EpisodeEnd::kTimeout},
    {EndCause::kSlow, "slow", EpisodeEnd::kTimeout},
    {EndCause::kFlipped, "flipped", EpisodeEnd::kDiverged},
    {EndCause::kOutOfBoundsX, "out-of-bounds-x", EpisodeEnd::kDiverged},
    {EndCause::kOutOfBoundsY, "out-of-bounds-y", EpisodeEnd::kDiverged},
    {EndCause::kBelowGround, "below-ground", EpisodeEnd::kDiverged},
    {EndCause::kAboveCeiling, "above-ceiling", EpisodeEnd::kDiverged},
    {EndCause::kNonFinite, "non-finite", EpisodeEnd::kDiverged},
    {EndCause::kError, "error", EpisodeEnd::kError},
    {EndCause::kUnknown, "unknown", std::nullopt},
};

const CauseName& entry(EndCause cause) {
  for (const CauseName& c : kCauseNames)
    if (c.cause == cause) return c;
  throw std::invalid_argument("EndCause: value " + std::to_string(static_cast<int>(cause)) + " has no name");
}

bool nan_or_nonnegative(double x) { return std::isnan(x) || (std::isfinite(x) && x >= 0.0); }

}  // namespace

std::string_view to_string(EndCause cause) { return entry(cause).name; }

EndCause end_cause_from_string(std::string_view name) {
  for (const CauseName& c : kCauseNames)
    if (c.name == name) return c.cause;
  throw std::invalid_argument("unknown end cause '" + std::string(name) + "'");
}

std::optional<EpisodeEnd> end_of(EndCause cause) { return entry(cause).end; }

std::string_view to_string(GroundReason reason) {
  switch (reason) {
    case GroundReason::kNone: return "";
    case GroundReason::kDescendingPlan: return "descending-plan";
    case GroundReason::kThrustDeficit: return "thrust-deficit";
    case GroundReason::kOther: return "other";
  }
  throw std::invalid_argument("GroundReason: value out of range");
}

GroundReason ground_reason_from_string(std::string_view name) {
  for (GroundReason r : {GroundReason::kNone, GroundReason::kDescendingPlan, GroundReason::kThrustDeficit,
                         GroundReason::kOther})
    if (to_string(r) == name) return r;
  throw std::invalid_argument("unknown ground reason '" + std::string(name) + "'");
}

void CollisionEvidence::validate() const {
  check::one_of("CollisionEvidence.surface", surface, {"tree", "bush", "ground", "mesh"});
  const std::pair<const char*, double> nonnegative[] = {
      {"since_plan_s", since_plan_s},          {"outside_px", outside_px},
      {"image_depth_m", image_depth_m},        {"tracking_error_m", tracking_error_m},
      {"plan_clearance_m", plan_clearance_m},
      {"tracking_margin_m", tracking_margin_m}};
  for (const auto& [name, value] : nonnegative)
    check::require(nan_or_nonnegative(value), std::string("CollisionEvidence.") + name, "must be NaN or >= 0", value);
  if ((surface == "ground") != (ground_reason != GroundReason::kNone))
    check::fail_text("CollisionEvidence.ground_reason", "must be set iff surface is ground (surface " +
                                                             check::quoted(surface) + ")",
                     check::quoted(to_string(ground_reason)));
}

void TimeoutEvidence::validate() const {
  check::positive("TimeoutEvidence.window_s", window_s);
  check::finite("TimeoutEvidence.progress_m", progress_m);
  check::require(std::isnan(found_share) || (found_share >= 0.0 && found_share <= 1.0), "TimeoutEvidence.found_share",
                 "must be NaN or in [0, 1]", found_share);
}

}  // namespace rappids
