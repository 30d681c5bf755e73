#include "bench/harness/config_json.hpp"

#include "bench/harness/config_fields.hpp"
#include "bench/harness/platform_profile_json.hpp"

namespace rappids {

nlohmann::json to_json(const StrategyParams& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : p.values()) j[k] = v;
  return j;
}

nlohmann::json to_json(const VariantSpec& v) {
  return {{"name", v.name},
          {"sampler", v.sampler},
          {"sampler_params", to_json(v.sampler_params)},
          {"utility", v.utility},
          {"utility_params", to_json(v.utility_params)},
          {"acceleration", to_string(v.acceleration)},
          {"yaw", to_string(v.yaw)},
          {"velocity_check", v.velocity_check ? "per-axis" : "off"},
          {"v_max_mps", v.v_max_mps},
          {"thrust_adaptation", to_string(v.adaptation)}};
}

nlohmann::json to_json(const EpisodeConfig& c) {
  const PlannerConfig& p = c.planner;
  const EpisodeSettings& s = c.settings;
  const Eigen::Vector3d mount = c.camera.X_BC.translation();
  nlohmann::json j = {
      {"planner",
       {{"sampler", p.sampler},
        {"sampler_params", to_json(p.sampler_params)},
        {"utility", p.utility},
        {"utility_params", to_json(p.utility_params)},
        {"velocity_limit", {{"enabled", p.velocity_limit.enabled}, {"v_max", p.velocity_limit.v_max}}}}},
      {"vehicle",
       {{"mass_kg", c.vehicle.vehicle.mass_kg},
        {"acceleration_source", to_string(c.vehicle.acceleration_source)},
        {"thrust_adaptation", to_string(c.vehicle.adaptation.mode)},
        {"physics_dt_s", c.vehicle.physics_dt_s},
        {"control_dt_s", c.vehicle.control_dt_s}}},
      {"yaw", {{"mode", to_string(c.yaw.mode)}, {"fixed_yaw_rad", c.yaw.fixed_yaw_rad}}},
      {"camera", {{"mount_p_BC", {mount.x(), mount.y(), mount.z()}}}}};
  write_fields(j["planner"]["input_limits"], p.input_limits);
  write_fields(j["planner"]["collision"], p.collision);
  write_fields(j["planner"]["budget"], p.budget);
  write_fields(j["vehicle"], c.vehicle.battery, "battery_");
  write_fields(j["camera"], c.camera.intrinsics);
  write_fields(j["camera"], c.camera.noise);
  write_fields(j["settings"], s);
  if (p.platform) j["planner"]["platform"] = to_json(*p.platform);
  return j;
}

}  // namespace rappids
