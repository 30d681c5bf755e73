// JSON (de)serialisation of FrameRecord / EpisodeRecord and JSON lines.
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "metrics/format_detail.hpp"
#include "metrics/record_lines.hpp"
#include "metrics/records.hpp"

namespace rappids {
namespace {

using nlohmann::json;

json number(double x) { return format_detail::json_number(x); }

json vec3(const Eigen::Vector3d& v) { return json::array({number(v.x()), number(v.y()), number(v.z())}); }

[[noreturn]] void bad_field(const std::string& where, const std::string& key, const std::string& why) {
  throw std::invalid_argument(where + ": field '" + key + "' " + why);
}

const json& field(const json& j, const std::string& where, const char* key) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected a JSON object, got " + j.type_name());
  const auto it = j.find(key);
  if (it == j.end()) bad_field(where, key, "is missing");
  return *it;
}

double read_double(const json& v, const std::string& where, const std::string& key) {
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  bad_field(where, key, "must be a number, null, \"inf\" or \"-inf\", got " + v.dump());
}

double get_double(const json& j, const std::string& where, const char* key) {
  return read_double(field(j, where, key), where, key);
}

std::uint64_t get_u64(const json& j, const std::string& where, const char* key) {
  const json& v = field(j, where, key);
  if (!v.is_number_unsigned()) {
    bad_field(where, key, "must be a non-negative integer, got " + v.dump());
  }
  return v.get<std::uint64_t>();
}

bool get_bool(const json& j, const std::string& where, const char* key) {
  const json& v = field(j, where, key);
  if (!v.is_boolean()) bad_field(where, key, "must be true or false, got " + v.dump());
  return v.get<bool>();
}

std::string get_string(const json& j, const std::string& where, const char* key) {
  const json& v = field(j, where, key);
  if (!v.is_string()) bad_field(where, key, "must be a string, got " + v.dump());
  return v.get<std::string>();
}

Eigen::Vector3d get_vec3(const json& j, const std::string& where, const char* key) {
  const json& v = field(j, where, key);
  if (!v.is_array() || v.size() != 3) bad_field(where, key, "must be an array of 3 numbers, got " + v.dump());
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = read_double(v[static_cast<std::size_t>(i)], where, key);
  return out;
}

json collision_json(const CollisionEvidence& c) {
  return json{{"surface", c.surface},
              {"contact_W", vec3(c.contact_W)},
              {"frame", c.frame ? json(*c.frame) : json(nullptr)},
              {"since_plan_s", number(c.since_plan_s)},
              {"pixel", json::array({number(c.pixel.x()), number(c.pixel.y())})},
              {"depth_m", number(c.depth_m)},
              {"outside_px", number(c.outside_px)},
              {"image_depth_m", number(c.image_depth_m)},
              {"planned_depth_m", number(c.planned_depth_m)},
              {"plan_clearance_m", number(c.plan_clearance_m)},
              {"certified_clearance_m", number(c.certified_clearance_m)},
              {"tracking_error_m", number(c.tracking_error_m)},
              {"tracking_margin_m", number(c.tracking_margin_m)},
              {"oracle_free", c.oracle_free ? json(*c.oracle_free) : json(nullptr)},
              {"ground_reason", std::string(to_string(c.ground_reason))}};
}

CollisionEvidence collision_from(const json& j, const std::string& where) {
  CollisionEvidence c;
  c.surface = get_string(j, where, "surface");
  c.contact_W = get_vec3(j, where, "contact_W");
  if (const json& f = field(j, where, "frame"); !f.is_null()) c.frame = get_u64(j, where, "frame");
  c.since_plan_s = get_double(j, where, "since_plan_s");
  const json& px = field(j, where, "pixel");
  if (!px.is_array() || px.size() != 2) bad_field(where, "pixel", "must be an array of 2 numbers, got " + px.dump());
  c.pixel = Eigen::Vector2d(read_double(px[0], where, "pixel"), read_double(px[1], where, "pixel"));
  c.depth_m = get_double(j, where, "depth_m");
  c.outside_px = get_double(j, where, "outside_px");
  c.image_depth_m = get_double(j, where, "image_depth_m");
  c.planned_depth_m = get_double(j, where, "planned_depth_m");
  c.plan_clearance_m = get_double(j, where, "plan_clearance_m");
  c.certified_clearance_m = get_double(j, where, "certified_clearance_m");
  c.tracking_error_m = get_double(j, where, "tracking_error_m");
  c.tracking_margin_m = get_double(j, where, "tracking_margin_m");
  if (const json& o = field(j, where, "oracle_free"); !o.is_null()) c.oracle_free = get_bool(j, where, "oracle_free");
  try {
    c.ground_reason = ground_reason_from_string(get_string(j, where, "ground_reason"));
  } catch (const std::invalid_argument& e) {
    bad_field(where, "ground_reason", e.what());
  }
  return c;
}

json timeout_json(const TimeoutEvidence& t) {
  return json{{"window_s", number(t.window_s)},
              {"progress_m", number(t.progress_m)},
              {"found_share", number(t.found_share)}};
}

TimeoutEvidence timeout_from(const json& j, const std::string& where) {
  TimeoutEvidence t;
  t.window_s = get_double(j, where, "window_s");
  t.progress_m = get_double(j, where, "progress_m");
  t.found_share = get_double(j, where, "found_share");
  return t;
}

json status_json(const StatusCounts& s) {
  json j = json::object();
  for (const CandidateStatus c : kAllCandidateStatuses) j[std::string(to_string(c))] = s[c];
  return j;
}

StatusCounts status_from(const json& j, const std::string& where) {
  StatusCounts s;
  for (const CandidateStatus c : kAllCandidateStatuses) s[c] = get_u64(j, where, std::string(to_string(c)).c_str());
  return s;
}

// The planner's stage times, in the order PlannerStageTimes declares them.
constexpr std::array<std::pair<const char*, double PlannerStageTimes::*>, 6> kStageFields = {{
    {"sampling_s", &PlannerStageTimes::sampling_s},
    {"cost_s", &PlannerStageTimes::cost_s},
    {"feasibility_s", &PlannerStageTimes::feasibility_s},
    {"velocity_s", &PlannerStageTimes::velocity_s},
    {"collision_s", &PlannerStageTimes::collision_s},
    {"pyramid_s", &PlannerStageTimes::pyramid_s},
}};

json stage_times_json(const PlannerStageTimes& t) {
  json j = json::object();
  for (const auto& [key, member] : kStageFields) j[key] = number(t.*member);
  return j;
}

PlannerStageTimes stage_times_from(const json& j, const std::string& where) {
  PlannerStageTimes t;
  for (const auto& [key, member] : kStageFields) t.*member = get_double(j, where, key);
  return t;
}

// Parses without validating (the episode validates once, frames included).
FrameRecord parse_frame(const json& j, const std::string& where) {
  FrameRecord f;
  f.t_s = get_double(j, where, "t_s");
  f.p_WB_true = get_vec3(j, where, "p_WB_true");
  f.v_WB_true = get_vec3(j, where, "v_WB_true");
  f.p_WB_est = get_vec3(j, where, "p_WB_est");
  f.v_WB_est = get_vec3(j, where, "v_WB_est");
  f.latency_cpu_s = get_double(j, where, "latency_cpu_s");
  f.latency_wall_s = get_double(j, where, "latency_wall_s");
  f.candidates_sampled = get_u64(j, where, "candidates_sampled");
  f.candidates_better = get_u64(j, where, "candidates_better");
  f.status = status_from(field(j, where, "status"), where + ".status");
  f.pyramids_built = get_u64(j, where, "pyramids_built");
  f.switched = get_bool(j, where, "switched");
  f.clearance_m = get_double(j, where, "clearance_m");
  f.battery_V = get_double(j, where, "battery_V");
  f.k_V = get_double(j, where, "k_V");
  f.k_M = get_double(j, where, "k_M");
  f.planned = get_bool(j, where, "planned");
  // Optional: written only by suites with a platform / planner latency in the loop.
  if (j.contains("model_time_s")) f.model_time_s = get_double(j, where, "model_time_s");
  if (const auto it = j.find("timing"); it != j.end()) {
    const std::string w = where + ".timing";
    f.timing = FrameTiming{get_double(*it, w, "camera_latency_s"), get_double(*it, w, "planner_latency_s"),
                           get_double(*it, w, "effect_t_s")};
  }
  return f;
}

}  // namespace

nlohmann::json to_json(const FrameRecord& f) {
  json j{{"t_s", number(f.t_s)},
              {"p_WB_true", vec3(f.p_WB_true)},
              {"v_WB_true", vec3(f.v_WB_true)},
              {"p_WB_est", vec3(f.p_WB_est)},
              {"v_WB_est", vec3(f.v_WB_est)},
              {"latency_cpu_s", number(f.latency_cpu_s)},
              {"latency_wall_s", number(f.latency_wall_s)},
              {"candidates_sampled", f.candidates_sampled},
              {"candidates_better", f.candidates_better},
              {"status", status_json(f.status)},
              {"pyramids_built", f.pyramids_built},
              {"switched", f.switched},
              {"clearance_m", number(f.clearance_m)},
              {"battery_V", number(f.battery_V)},
              {"k_V", number(f.k_V)},
              {"k_M", number(f.k_M)},
              {"planned", f.planned}};
  if (!std::isnan(f.model_time_s)) j["model_time_s"] = number(f.model_time_s);
  if (f.timing)
    j["timing"] = json{{"camera_latency_s", number(f.timing->camera_latency_s)},
                       {"planner_latency_s", number(f.timing->planner_latency_s)},
                       {"effect_t_s", number(f.timing->effect_t_s)}};
  return j;
}

FrameRecord frame_from_json(const nlohmann::json& j) {
  FrameRecord f = parse_frame(j, "FrameRecord");
  f.validate();
  return f;
}

nlohmann::json to_json(const EpisodeRecord& e, FramesInJson frames) {
  json j{{"schema", std::string(kEpisodeSchema)},
         {"suite", e.suite},
         {"variant", e.variant},
         {"scene_set", e.scene_set},
         {"scene_seed", e.scene_seed},
         {"episode", e.episode},
         {"episode_seed", e.episode_seed},
         {"end", std::string(to_string(e.end))},
         {"end_message", e.end_message},
         {"cause", std::string(to_string(e.cause))},
         {"collision", e.collision ? collision_json(*e.collision) : json(nullptr)},
         {"timeout", e.timeout ? timeout_json(*e.timeout) : json(nullptr)},
         {"end_time_s", number(e.end_time_s)},
         {"time_to_goal_s", number(e.time_to_goal_s)},
         {"path_length_m", number(e.path_length_m)},
         {"mean_speed_mps", number(e.mean_speed_mps)},
         {"max_speed_mps", number(e.max_speed_mps)},
         {"max_abs_v_W", vec3(e.max_abs_v_W)},
         {"min_clearance_m", number(e.min_clearance_m)},
         {"tracking_error_mean_m", number(e.tracking_error_mean_m)},
         {"tracking_error_max_m", number(e.tracking_error_max_m)},
         {"latency_cpu_s", json{{"p50", number(e.latency_cpu_s.p50)},
                                {"p90", number(e.latency_cpu_s.p90)},
                                {"p99", number(e.latency_cpu_s.p99)},
                                {"max", number(e.latency_cpu_s.max)},
                                {"mean", number(e.latency_cpu_s.mean)}}},
         {"frames_planned", e.frames_planned},
         {"frames_without_trajectory", e.frames_without_trajectory},
         {"squared_jerk_integral", number(e.squared_jerk_integral)},
         {"mean_utility", number(e.mean_utility)},
         {"status_totals", status_json(e.status_totals)},
         {"planner_stage_wall_s", stage_times_json(e.planner_stage_wall_s)}};
  if (frames == FramesInJson::kInclude) {
    json arr = json::array();
    for (const auto& f : e.frames) arr.push_back(to_json(f));
    j["frames"] = std::move(arr);
  }
  return j;
}

EpisodeRecord episode_from_json(const nlohmann::json& j) {
  const std::string where = "EpisodeRecord";
  const std::string schema = get_string(j, where, "schema");
  const bool v1 = schema == kEpisodeSchemaV1;
  if (schema != kEpisodeSchema && !v1) {
    bad_field(where, "schema",
              "is '" + schema + "', expected '" + std::string(kEpisodeSchema) + "' (or '" +
                  std::string(kEpisodeSchemaV1) + "')");
  }
  EpisodeRecord e;
  e.suite = get_string(j, where, "suite");
  e.variant = get_string(j, where, "variant");
  e.scene_set = get_string(j, where, "scene_set");
  e.scene_seed = get_u64(j, where, "scene_seed");
  e.episode = get_u64(j, where, "episode");
  e.episode_seed = get_u64(j, where, "episode_seed");
  e.end = episode_end_from_string(get_string(j, where, "end"));
  e.end_message = get_string(j, where, "end_message");
  if (v1) {  // before causes: only the trivial ones are known
    e.cause = e.end == EpisodeEnd::kReached ? EndCause::kReached
              : e.end == EpisodeEnd::kError ? EndCause::kError
                                            : EndCause::kUnknown;
  } else {
    try {
      e.cause = end_cause_from_string(get_string(j, where, "cause"));
    } catch (const std::invalid_argument& ex) {
      bad_field(where, "cause", ex.what());
    }
    if (const json& c = field(j, where, "collision"); !c.is_null()) e.collision = collision_from(c, where + ".collision");
    if (const json& t = field(j, where, "timeout"); !t.is_null()) e.timeout = timeout_from(t, where + ".timeout");
  }
  e.end_time_s = get_double(j, where, "end_time_s");
  e.time_to_goal_s = get_double(j, where, "time_to_goal_s");
  e.path_length_m = get_double(j, where, "path_length_m");
  e.mean_speed_mps = get_double(j, where, "mean_speed_mps");
  e.max_speed_mps = get_double(j, where, "max_speed_mps");
  e.max_abs_v_W = get_vec3(j, where, "max_abs_v_W");
  e.min_clearance_m = get_double(j, where, "min_clearance_m");
  e.tracking_error_mean_m = get_double(j, where, "tracking_error_mean_m");
  e.tracking_error_max_m = get_double(j, where, "tracking_error_max_m");
  {
    const json& l = field(j, where, "latency_cpu_s");
    const std::string lw = where + ".latency_cpu_s";
    e.latency_cpu_s.p50 = get_double(l, lw, "p50");
    e.latency_cpu_s.p90 = get_double(l, lw, "p90");
    e.latency_cpu_s.p99 = get_double(l, lw, "p99");
    e.latency_cpu_s.max = get_double(l, lw, "max");
    e.latency_cpu_s.mean = get_double(l, lw, "mean");
  }
  e.frames_planned = get_u64(j, where, "frames_planned");
  e.frames_without_trajectory = get_u64(j, where, "frames_without_trajectory");
  e.squared_jerk_integral = get_double(j, where, "squared_jerk_integral");
  e.mean_utility = get_double(j, where, "mean_utility");
  e.status_totals = status_from(field(j, where, "status_totals"), where + ".status_totals");
  if (const auto it = j.find("planner_stage_wall_s"); it != j.end())  // absent in records before it existed
    e.planner_stage_wall_s = stage_times_from(*it, where + ".planner_stage_wall_s");
  if (const auto it = j.find("frames"); it != j.end()) {
    if (!it->is_array()) bad_field(where, "frames", "must be an array, got " + std::string(it->type_name()));
    e.frames.reserve(it->size());
    for (std::size_t i = 0; i < it->size(); ++i) {
      e.frames.push_back(parse_frame((*it)[i], where + ".frames[" + std::to_string(i) + "]"));
    }
  }
  e.validate();
  return e;
}

void to_json(nlohmann::json& j, const FrameRecord& frame) { j = to_json(frame); }
void from_json(const nlohmann::json& j, FrameRecord& frame) { frame = frame_from_json(j); }
void to_json(nlohmann::json& j, const EpisodeRecord& episode) { j = to_json(episode); }
void from_json(const nlohmann::json& j, EpisodeRecord& episode) { episode = episode_from_json(j); }

std::string to_json_line(const EpisodeRecord& episode, FramesInJson frames) {
  // dump(): compact, sorted keys, shortest round-trip doubles; throw on
  // invalid UTF-8 in names rather than writing an unreadable line.
  std::string line = to_json(episode, frames).dump();
  line.push_back('\n');
  return line;
}

std::vector<EpisodeRecord> read_episode_records(const std::filesystem::path& path) {
  std::vector<EpisodeRecord> out;
  for_each_record_line(path, {}, [&](json&& record, std::size_t line) {
    try {
      out.push_back(episode_from_json(record));
    } catch (const std::exception& e) {
      throw std::invalid_argument(path.string() + ":" + std::to_string(line) + ": " + e.what());
    }
  });
  return out;
}

}  // namespace rappids
