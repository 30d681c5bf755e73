#include "metrics/records.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "metrics/statistics.hpp"
#include "scenes/check.hpp"

namespace rappids {
namespace {

void nan_or_non_negative(const std::string& field, double x) {
  check::require(std::isnan(x) || (std::isfinite(x) && x >= 0.0), field, "must be NaN or finite and >= 0", x);
}

}  // namespace

std::string_view to_string(EpisodeEnd end) {
  switch (end) {
    case EpisodeEnd::kReached: return "reached";
    case EpisodeEnd::kCollision: return "collision";
    case EpisodeEnd::kTimeout: return "timeout";
    case EpisodeEnd::kDiverged: return "diverged";
    case EpisodeEnd::kError: return "error";
  }
  throw std::invalid_argument("EpisodeEnd value " + std::to_string(static_cast<int>(end)) +
                              " is not a known end");
}

EpisodeEnd episode_end_from_string(std::string_view name) {
  for (EpisodeEnd e : {EpisodeEnd::kReached, EpisodeEnd::kCollision, EpisodeEnd::kTimeout,
                       EpisodeEnd::kDiverged, EpisodeEnd::kError}) {
    if (to_string(e) == name) return e;
  }
  throw std::invalid_argument("episode end '" + std::string(name) +
                              "' is unknown (expected reached, collision, timeout, diverged or error)");
}

void FrameRecord::validate() const {
  check::non_negative("FrameRecord.t_s", t_s);
  nan_or_non_negative("FrameRecord.latency_cpu_s", latency_cpu_s);
  nan_or_non_negative("FrameRecord.latency_wall_s", latency_wall_s);
  nan_or_non_negative("FrameRecord.model_time_s", model_time_s);
  if (timing) {
    check::non_negative("FrameRecord.timing.camera_latency_s", timing->camera_latency_s);
    check::non_negative("FrameRecord.timing.planner_latency_s", timing->planner_latency_s);
    check::require(timing->effect_t_s >= t_s, "FrameRecord.timing.effect_t_s", "must be >= t_s (" + check::number(t_s) + ")",
                   timing->effect_t_s);
  }
  const std::string sampled = " (" + check::number(candidates_sampled) + ")";
  check::require(candidates_better <= candidates_sampled, "FrameRecord.candidates_better",
                 "must be <= candidates_sampled" + sampled, candidates_better);
  check::require(status.total() <= candidates_sampled, "FrameRecord.status",
                 "total must be <= candidates_sampled" + sampled, status.total());
  check::require(std::isnan(battery_V) || (std::isfinite(battery_V) && battery_V > 0.0), "FrameRecord.battery_V",
                 "must be NaN or finite and > 0", battery_V);
  check::finite("FrameRecord.k_V", k_V);
  check::finite("FrameRecord.k_M", k_M);
}

void EpisodeRecord::validate() const {
  check::non_empty("EpisodeRecord.variant", variant);
  check::non_empty("EpisodeRecord.scene_set", scene_set);
  if (end == EpisodeEnd::kReached) {
    check::require(std::isfinite(time_to_goal_s) && time_to_goal_s >= 0.0, "EpisodeRecord.time_to_goal_s",
                   "must be finite and >= 0 when end = reached", time_to_goal_s);
  } else {
    check::require(std::isnan(time_to_goal_s), "EpisodeRecord.time_to_goal_s",
                   "must be NaN when end = " + std::string(to_string(end)), time_to_goal_s);
  }
  (void)to_string(end);  // rejects out-of-range enum values
  check::require(std::isnan(end_time_s) || end_time_s >= 0.0, "EpisodeRecord.end_time_s", "must be NaN or >= 0",
                 end_time_s);
  nan_or_non_negative("EpisodeRecord.path_length_m", path_length_m);
  nan_or_non_negative("EpisodeRecord.mean_speed_mps", mean_speed_mps);
  nan_or_non_negative("EpisodeRecord.max_speed_mps", max_speed_mps);
  nan_or_non_negative("EpisodeRecord.tracking_error_mean_m", tracking_error_mean_m);
  nan_or_non_negative("EpisodeRecord.tracking_error_max_m", tracking_error_max_m);
  nan_or_non_negative("EpisodeRecord.squared_jerk_integral", squared_jerk_integral);
  for (std::size_t i = 0; i < 3; ++i) {
    const double v = max_abs_v_W[static_cast<int>(i)];
    check::require(std::isnan(v) || v >= 0.0, check::indexed("EpisodeRecord.max_abs_v_W", i), "must be NaN or >= 0", v);
  }
  for (const auto& [name, x] : {std::pair{"p50", latency_cpu_s.p50}, std::pair{"p90", latency_cpu_s.p90},
                               std::pair{"p99", latency_cpu_s.p99}, std::pair{"max", latency_cpu_s.max},
                               std::pair{"mean", latency_cpu_s.mean}}) {
    nan_or_non_negative(std::string("EpisodeRecord.latency_cpu_s.") + name, x);
  }
  if (cause != EndCause::kUnknown && end_of(cause) != end)
    check::fail_text("EpisodeRecord.cause", "must be a cause of end = " + std::string(to_string(end)),
                     check::quoted(to_string(cause)));
  const bool known = cause != EndCause::kUnknown;
  if (collision.has_value() != (known && end == EpisodeEnd::kCollision))
    check::fail_text("EpisodeRecord.collision", "must be present iff end = collision with a known cause",
                     collision ? "present" : "absent");
  if (timeout.has_value() != (known && end == EpisodeEnd::kTimeout))
    check::fail_text("EpisodeRecord.timeout", "must be present iff end = timeout with a known cause",
                     timeout ? "present" : "absent");
  if (collision) collision->validate();
  if (timeout) timeout->validate();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    try {
      frames[i].validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("EpisodeRecord (variant '" + variant + "', scene_set '" + scene_set +
                                  "', seed " + std::to_string(scene_seed) + ", episode " +
                                  std::to_string(episode) + ") frames[" + std::to_string(i) +
                                  "]: " + e.what());
    }
  }
}

LatencySummary summarize_latency(std::span<const FrameRecord> frames) {
  std::vector<double> lat;
  lat.reserve(frames.size());
  for (const auto& f : frames) {
    if (f.planned && !std::isnan(f.latency_cpu_s)) lat.push_back(f.latency_cpu_s);
  }
  LatencySummary s;
  if (lat.empty()) return s;
  assign_tail(s, tail_summary(lat));
  return s;
}

StatusCounts sum_status(std::span<const FrameRecord> frames) {
  StatusCounts s;
  for (const auto& f : frames) s += f.status;
  return s;
}

}  // namespace rappids
