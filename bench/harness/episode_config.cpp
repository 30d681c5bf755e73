#include "bench/harness/episode_config.hpp"

#include <stdexcept>
#include <string>

namespace rappids {

const char* to_string(PlannerLatencyMode m) {
  const char* name = fields::name_of(kPlannerLatencyModeNames, m);
  return name ? name : "unknown";
}

PlannerLatencyMode planner_latency_mode_from_string(const std::string& s) {
  PlannerLatencyMode m{};
  if (!fields::value_of(kPlannerLatencyModeNames, s, m))
    throw std::invalid_argument("unknown planner latency '" + s + "' (" + fields::names_text(kPlannerLatencyModeNames) +
                                ")");
  return m;
}

void EpisodeSettings::validate() const {
  fields::validate(*this, "EpisodeSettings");
  check::require(camera_rate_hz <= control_rate_hz, "EpisodeSettings.camera_rate_hz",
                 "must be <= control_rate_hz (" + check::number(control_rate_hz) + ")", camera_rate_hz);
}

void EpisodeConfig::validate() const {
  planner.validate();
  vehicle.validate();
  yaw.validate();
  camera.validate();
  settings.validate();
  if (settings.planner_latency == PlannerLatencyMode::kModel && !planner.platform)
    throw std::invalid_argument(
        "EpisodeSettings.planner_latency is model but there is no platform to model it on (planner.platform)");
}

}  // namespace rappids
