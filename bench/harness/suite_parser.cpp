// parse_suite / load_suite: YAML -> Suite, every error located (file, line,
// key path, value). The format is documented in suite.hpp.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include "bench/harness/config_fields.hpp"
#include "bench/harness/platform_profile_json.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_sweep.hpp"
#include "bench/harness/yaml_reader.hpp"
#include "scenes/forest_spec_json.hpp"

namespace rappids {
namespace {

using Opt = std::optional<YamlValue>;

// --- typed scalars with range rules ----------------------------------------

std::string format_number(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

using Rule = bool (*)(double);
bool positive(double x) { return std::isfinite(x) && x > 0; }
bool non_negative(double x) { return std::isfinite(x) && x >= 0; }
bool finite(double x) { return std::isfinite(x); }

double number(const YamlValue& v, Rule ok, const char* rule) {
  const double x = v.as_number();
  if (!ok(x)) v.fail(rule);
  return x;
}

std::int64_t integer(const YamlValue& v, std::int64_t lo, std::int64_t hi) {
  const std::int64_t x = v.as_integer();
  if (x < lo || x > hi) v.fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

// Reads an optional number into `out`; returns the value (to blame in cross-field checks).
Opt read_number(const YamlMap& m, const char* key, double& out, Rule ok, const char* rule) {
  Opt v = m.get(key);
  if (v) out = number(*v, ok, rule);
  return v;
}

std::string name_of(const YamlValue& v, const char* what) {
  const std::string s = v.as_string();
  if (!is_valid_suite_name(s))
    v.fail(std::string("invalid ") + what + " name: use letters, digits and _ . + - (starting with a letter or digit)");
  return s;
}

// An enum read through one of the project's from_string functions, which
// throw std::invalid_argument listing the valid names.
template <class F>
auto parse_enum(const YamlValue& v, F&& from_string) {
  const std::string s = v.as_string();
  try {
    return from_string(s);
  } catch (const std::invalid_argument& e) {
    v.fail(e.what());
  }
}

bool velocity_check_from_string(const std::string& s) {
  if (s == "per-axis") return true;
  if (s == "off") return false;
  throw std::invalid_argument("unknown velocity_check '" + s + "'; valid: off, per-axis");
}

// The value to blame for a violated relation between two keys: the first of
// them given in this section.
const YamlValue& blame(const Opt& first, const Opt& second) { return first ? *first : *second; }

// --- episode ----------------------------------------------------------------

void parse_camera(const YamlValue& section, DepthCameraSpec& cam) {
  const YamlMap m(section, joined_keys({fields::suite_keys<PinholeIntrinsics>(), fields::suite_keys<DepthNoise>()}));
  PinholeIntrinsics& K = cam.intrinsics;
  const PinholeIntrinsics before = K;
  read_fields(m, K);
  const Opt width = m.get("width"), height = m.get("height"), cx = m.get("cx"), cy = m.get("cy");
  // A new resolution alone keeps the field of view: fx, cx (fy, cy) not given scale with it.
  if (width) {
    const double scale = static_cast<double>(K.width) / before.width;
    if (!m.get("fx")) K.fx = before.fx * scale;
    if (!cx) K.cx = before.cx * scale;
  }
  if (height) {
    const double scale = static_cast<double>(K.height) / before.height;
    if (!m.get("fy")) K.fy = before.fy * scale;
    if (!cy) K.cy = before.cy * scale;
  }
  if ((cx || width) && !(K.cx >= 0 && K.cx <= K.width)) blame(cx, width).fail("cx must be in [0, width]");
  if ((cy || height) && !(K.cy >= 0 && K.cy <= K.height)) blame(cy, height).fail("cy must be in [0, height]");
  // The depth image's uint16 millimetres hold 1 mm .. 65.535 m (DepthCameraSpec::validate).
  const Opt min_range = m.get("min_range"), max_range = m.get("max_range");
  if (min_range && !(K.min_range >= 0.001 && K.min_range < 65.535)) min_range->fail("must be in [0.001, 65.535) [m]");
  if (max_range && !(K.max_range <= 65.535)) max_range->fail("must be in (0, 65.535] [m]");
  if ((min_range || max_range) && !(K.max_range > K.min_range))
    blame(max_range, min_range).fail("max_range must be > min_range");
  read_fields(m, cam.noise);
}

void parse_battery(const YamlValue& section, BatteryParams& b) {
  read_fields(YamlMap(section, fields::suite_keys<BatteryParams>()), b);
}

/// A goal distance and where it was given.
struct GoalDistance {
  double value = 0;
  YamlValue where;
};

void parse_episode(const YamlValue& section, EpisodeConfig& c, std::optional<GoalDistance>& goal) {
  const YamlMap m(section, joined_keys({fields::suite_keys<EpisodeSettings>(), {"goal_distance", "camera", "battery"}}));
  EpisodeSettings& s = c.settings;
  read_fields(m, s);
  if (const Opt v = m.get("goal_distance")) goal = GoalDistance{number(*v, positive, "must be finite and > 0 [m]"), *v};
  const Opt camera_rate = m.get("camera_rate_hz"), control_rate = m.get("control_rate_hz");
  if ((camera_rate || control_rate) && !(s.camera_rate_hz <= s.control_rate_hz))
    blame(camera_rate, control_rate).fail("camera_rate_hz must be <= control_rate_hz (" +
                                          format_number(s.control_rate_hz) + ")");
  if (control_rate) c.vehicle.control_dt_s = 1.0 / s.control_rate_hz;
  if (const Opt v = m.get("camera")) parse_camera(*v, c.camera);
  if (const Opt v = m.get("battery")) parse_battery(*v, c.vehicle.battery);
}

// --- planner ----------------------------------------------------------------

void parse_planner(const YamlValue& section, PlannerConfig& p, const std::filesystem::path& suite_dir) {
  const YamlMap m(section, joined_keys({{"platform"}, fields::suite_keys<PlannerBudget>(),
                                       fields::suite_keys<CollisionCheckerConfig>(), fields::suite_keys<InputLimits>()}));
  if (const Opt v = m.get("platform")) {
    try {
      p.platform = load_platform_profile(find_platform_profile(v->as_string(), suite_dir));
    } catch (const std::invalid_argument& e) {
      v->fail(e.what());
    }
  }
  read_fields(m, p.budget);
  const Opt candidates = m.get("candidates"), max_time = m.get("max_time_s"), max_model = m.get("max_model_time_s");
  if (max_model && p.budget.max_model_time_s > 0 && !p.platform)
    max_model->fail("needs a platform to model the time on (planner.platform, e.g. xavier)");
  if ((candidates || max_time || max_model) && p.budget.max_candidates == -1 && p.budget.max_time_s == -1.0 &&
      p.budget.max_model_time_s == -1.0)
    (candidates ? *candidates : max_time ? *max_time : *max_model)
        .fail("candidates, max_time_s and max_model_time_s may not all be -1 (no budget)");
  read_fields(m, p.collision);
  InputLimits& lim = p.input_limits;
  read_fields(m, lim);
  const Opt f_min = m.get("f_min"), f_max = m.get("f_max");
  if ((f_min || f_max) && !(lim.f_min < lim.f_max)) blame(f_max, f_min).fail("f_max must be > f_min");
}

// --- variants ---------------------------------------------------------------

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

StrategyParams parse_params(const YamlValue& section) {
  const YamlMap m(section);
  StrategyParams p;
  for (const std::string& k : m.keys()) p.set(k, number(*m.get(k), finite, "must be a finite number"));
  return p;
}

// One strategy (sampler or utility): name, params, checked by making it.
template <class Make>
void parse_strategy(const YamlMap& m, const char* name_key, const char* params_key,
                    const std::vector<std::string>& registered, const char* what, std::string& name,
                    StrategyParams& params, Make&& make) {
  const Opt name_v = m.get(name_key), params_v = m.get(params_key);
  if (name_v) {
    const std::string n = name_v->as_string();
    if (!contains(registered, n))
      name_v->fail(std::string("unknown ") + what + "; registered " + what + "s: " + joined(registered));
    if (n != name) params = {};  // a different strategy starts from its own defaults
    name = n;
  }
  if (params_v) params = parse_params(*params_v);
  if (!name_v && !params_v) return;
  try {
    make(name, params);
  } catch (const std::invalid_argument& e) {
    (params_v ? *params_v : *name_v).fail(e.what());
  }
}

VariantSpec parse_variant(const YamlValue& v, const StrategyRegistry& registry) {
  if (v.kind() == YamlKind::kString) {
    const std::string name = v.as_string();
    try {
      return predefined_variant(name);
    } catch (const std::invalid_argument& e) {
      v.fail(e.what());
    }
  }
  if (v.kind() != YamlKind::kMap)
    v.fail(std::string("must be a predefined variant name or a variant definition (a mapping), not ") +
           yaml_kind_name(v.kind()));
  const YamlMap m(v, {"name", "base", "sampler", "sampler_params", "utility", "utility_params", "acceleration", "yaw",
                      "velocity_check", "v_max", "thrust_adaptation"});
  const YamlValue name_v = m.require("name");
  const std::string name = name_of(name_v, "variant");
  VariantSpec spec = paper_variant();
  if (const Opt b = m.get("base")) {
    const std::string base_name = b->as_string();
    try {
      spec = predefined_variant(base_name);
    } catch (const std::invalid_argument& e) {
      b->fail(e.what());
    }
  }
  bool predefined = false;
  for (const VariantSpec& p : predefined_variants()) predefined = predefined || p.name == name;
  if (predefined)
    name_v.fail("is a predefined variant; list it by name, or give the definition another name");
  spec.name = name;
  const StrategyRegistry::Names names = registry.names();
  parse_strategy(m, "sampler", "sampler_params", names.samplers, "sampler", spec.sampler, spec.sampler_params,
                 [&](const std::string& n, const StrategyParams& p) { registry.make_sampler(n, p); });
  parse_strategy(m, "utility", "utility_params", names.utilities, "utility", spec.utility, spec.utility_params,
                 [&](const std::string& n, const StrategyParams& p) { registry.make_utility(n, p); });
  if (const Opt a = m.get("acceleration")) spec.acceleration = parse_enum(*a, acceleration_source_from_string);
  if (const Opt a = m.get("yaw")) spec.yaw = parse_enum(*a, yaw_mode_from_string);
  if (const Opt a = m.get("velocity_check")) spec.velocity_check = parse_enum(*a, velocity_check_from_string);
  read_number(m, "v_max", spec.v_max_mps, positive, "must be finite and > 0 [m/s]");
  if (const Opt a = m.get("thrust_adaptation"))
    spec.adaptation = parse_enum(*a, thrust_adaptation_mode_from_string);
  return spec;
}

// --- scene sets -------------------------------------------------------------

/// Parsed but not yet validated as a whole.
struct ParsedSceneSet {
  SuiteSceneSet set;
  YamlValue where;
  Opt episode, planner;  // the set's own sections
};

// "ForestSpec.<field> ..." or "ForestSpec: unknown field '<field>'" -> field.
std::string forest_field_of(const std::string& message) {
  std::smatch m;
  static const std::regex kField("ForestSpec\\.([A-Za-z_]+)");
  static const std::regex kUnknown("unknown field '([^']*)'");
  if (std::regex_search(message, m, kField) || std::regex_search(message, m, kUnknown)) return m[1];
  return "";
}

Eigen::Vector3d parse_point(const YamlValue& v) {
  const std::vector<YamlValue> xs = v.elements();
  if (xs.size() != 3) v.fail("must be a list [x, y, z] of three numbers [m]");
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k)
    p[k] = number(xs[static_cast<std::size_t>(k)], [](double x) { return std::isfinite(x) && std::abs(x) <= 1e6; },
                  "must be finite with |value| <= 1e6 [m]");
  return p;
}

/// A mesh scene set's `mesh` section; a relative path is resolved against
/// the folder of the suite file `source_name`. Every scene is loaded and
/// checked here, so a bad mesh or mission stops the suite before it runs.
MeshSceneSpec parse_mesh(const YamlValue& section, const std::string& source_name) {
  const YamlMap m(section, {"path", "unit_m", "up", "ground_z", "area_margin", "missions"});
  MeshSceneSpec spec;
  const YamlValue path_v = m.require("path");
  std::filesystem::path path = path_v.as_string();
  if (path.empty()) path_v.fail("must name a mesh file or a directory of mesh files");
  if (path.is_relative()) path = (std::filesystem::path(source_name).parent_path() / path).lexically_normal();
  spec.path = path.string();
  read_number(m, "unit_m", spec.import.unit_m, [](double x) { return x >= 1e-9 && x <= 1e6; },
              "must be in [1e-9, 1e6] [m per file unit]");
  if (const Opt v = m.get("up")) spec.import.up = parse_enum(*v, up_axis_from_string);
  read_number(m, "ground_z", spec.ground_z, [](double x) { return std::isfinite(x) && std::abs(x) <= 1e6; },
              "must be finite with |value| <= 1e6 [m]");
  read_number(m, "area_margin", spec.area_margin, [](double x) { return x >= 0 && x <= 1e4; }, "must be in [0, 1e4] [m]");
  const YamlValue missions_v = m.require("missions");
  const std::vector<YamlValue> items = missions_v.elements();
  if (items.empty()) missions_v.fail("must list at least one {start: [x, y, z], goal: [x, y, z]}");
  if (items.size() > MeshSceneSpec::kMaxMissions)
    missions_v.fail("has more than " + std::to_string(MeshSceneSpec::kMaxMissions) + " missions");
  spec.missions.clear();
  for (const YamlValue& item : items) {
    const YamlMap mm(item, {"start", "goal"});
    spec.missions.push_back({parse_point(mm.require("start")), parse_point(mm.require("goal"))});
  }
  try {
    spec.validate();
  } catch (const std::invalid_argument& e) {
    section.fail(e.what());
  }
  try {
    validate_mesh_scenes(spec);
  } catch (const std::invalid_argument& e) {
    (std::string(e.what()).find("missions[") != std::string::npos ? missions_v : path_v).fail(e.what());
  }
  return spec;
}

/// What every scene set (forest or mesh) takes alike: first_seed,
/// episodes_per_scene, and its episode and planner overrides of the suite's
/// settings (planner platforms are found beside the suite file). Returns
/// the set's own goal_distance, if its episode section gives one.
std::optional<GoalDistance> parse_set_settings(const YamlMap& m, ParsedSceneSet& out, const EpisodeConfig& suite_base,
                                               const std::string& source_name) {
  SuiteSceneSet& s = out.set;
  if (const Opt f = m.get("first_seed"))
    s.first_seed = static_cast<std::uint64_t>(integer(*f, 0, std::numeric_limits<std::int64_t>::max() - 10'000'000));
  if (const Opt f = m.get("episodes_per_scene"))
    s.episodes_per_scene = static_cast<std::uint64_t>(integer(*f, 1, 1'000'000));
  s.base = suite_base;
  std::optional<GoalDistance> set_goal;
  if (out.episode) parse_episode(*out.episode, s.base, set_goal);
  if (out.planner) parse_planner(*out.planner, s.base.planner, std::filesystem::path(source_name).parent_path());
  return set_goal;
}

ParsedSceneSet parse_scene_set(const YamlValue& v, const EpisodeConfig& suite_base,
                               const std::optional<GoalDistance>& suite_goal, const std::string& source_name) {
  const YamlMap m(v, {"name", "family", "density", "spec", "seeds", "first_seed", "episodes_per_scene", "episode",
                      "planner", "mesh"});
  ParsedSceneSet out{SuiteSceneSet{}, v, m.get("episode"), m.get("planner")};
  SuiteSceneSet& s = out.set;
  s.name = name_of(m.require("name"), "scene set");
  if (const Opt mesh = m.get("mesh")) {
    for (const char* forest_key : {"family", "density", "spec", "seeds"})
      if (const Opt f = m.get(forest_key))
        f->fail(std::string("does not apply to a mesh scene set (its scenes are the mesh files x missions)"));
    s.family = "mesh";
    s.mesh = parse_mesh(*mesh, source_name);
    s.mesh_path_as_written = YamlMap(*mesh).get("path")->as_string();
    s.seeds = mesh_scene_count(*s.mesh);
    const std::optional<GoalDistance> set_goal = parse_set_settings(m, out, suite_base, source_name);
    if (set_goal) set_goal->where.fail("does not apply to a mesh scene set (its missions give the goals)");
    return out;
  }
  ForestSpec preset = ForestSpec::preset("medium");
  if (const Opt f = m.get("family")) {
    s.family = f->as_string();
    try {
      preset = ForestSpec::preset(s.family);
    } catch (const std::invalid_argument& e) {
      f->fail(e.what());
    }
  }
  s.seeds = static_cast<std::uint64_t>(integer(m.require("seeds"), 1, 10'000'000));
  const std::optional<GoalDistance> set_goal = parse_set_settings(m, out, suite_base, source_name);

  // The spec: preset <- goal_distance <- density <- spec, each value remembered for errors.
  nlohmann::json overrides = nlohmann::json::object();
  std::map<std::string, YamlValue> origin;
  const std::optional<GoalDistance>& goal = set_goal ? set_goal : suite_goal;
  if (goal) {
    overrides["goal_distance"] = goal->value;
    origin.emplace("goal_distance", goal->where);
  }
  const Opt density = m.get("density");
  if (density) {
    overrides["density"] = number(*density, non_negative, "must be finite and >= 0 [trees/m^2]");
    origin.emplace("density", *density);
  }
  if (const Opt spec = m.get("spec")) {
    const YamlMap sm(*spec);
    for (const std::string& k : sm.keys()) {
      const YamlValue kv = *sm.get(k);
      if (k == "density" && density) kv.fail("density is given twice (also " + density->path() + ")");
      if (k == "goal_distance" && set_goal)
        kv.fail("goal_distance is given twice (also " + set_goal->where.path() + ")");
      overrides[k] = kv.to_json();
      origin.insert_or_assign(k, kv);
    }
  }
  try {
    s.spec = forest_spec_from_json(overrides, preset);
  } catch (const std::invalid_argument& e) {
    const auto it = origin.find(forest_field_of(e.what()));
    if (it != origin.end()) it->second.fail(e.what());
    v.fail(std::string("invalid forest spec: ") + e.what());
  }
  return out;
}

// --- the whole suite --------------------------------------------------------

// The keys a sweep may set (suite_sweep.hpp): every setting, no name or seed counts.
const std::vector<std::string> kSweepableSetKeys = {"family", "density", "spec", "episode", "planner"};
const std::vector<std::string> kSweepableVariantKeys = {"base",         "sampler", "sampler_params",
                                                        "utility",      "utility_params", "acceleration",
                                                        "yaw",          "velocity_check", "v_max",
                                                        "thrust_adaptation"};

// Runs f; a std::invalid_argument becomes a SuiteError at `where`.
template <class F>
void located(const YamlValue& where, const std::string& context, F&& f) {
  try {
    f();
  } catch (const SuiteError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    where.fail(context + e.what());
  }
}

}  // namespace

Suite parse_suite(const std::string& yaml_text, const std::string& source_name, const StrategyRegistry& registry) {
  const YamlValue root = parse_yaml_document(yaml_text, source_name);
  const YamlMap top(root, {"suite", "description", "seed", "scene_sets", "variants", "episode", "planner"});
  Suite suite;
  suite.source = source_name;
  suite.name = name_of(top.require("suite"), "suite");
  if (const Opt d = top.get("description")) suite.description = d->as_string();
  if (const Opt s = top.get("seed"))
    suite.seed = static_cast<std::uint64_t>(integer(*s, 0, std::numeric_limits<std::int64_t>::max()));

  EpisodeConfig base;
  // Suites model the planner's latency unless they say otherwise (the C++
  // default, for scripted episodes without a platform, is none).
  base.settings.planner_latency = PlannerLatencyMode::kModel;
  std::optional<GoalDistance> goal;
  const Opt episode = top.get("episode"), planner = top.get("planner");
  if (episode) parse_episode(*episode, base, goal);
  const std::filesystem::path suite_dir = std::filesystem::path(source_name).parent_path();
  if (planner) parse_planner(*planner, base.planner, suite_dir);

  const YamlValue sets_v = top.require("scene_sets");
  const std::vector<YamlValue> set_items = sets_v.elements();
  if (set_items.empty()) sets_v.fail("must list at least one scene set");
  std::vector<ParsedSceneSet> sets;
  for (const YamlValue& swept : set_items) {
    const std::vector<SweepPoint> points = expand_sweep(swept, kSweepableSetKeys);
    for (const SweepPoint& point : points) {
      const YamlValue& item = point.item;
      ParsedSceneSet p = parse_scene_set(item, base, goal, source_name);
      if (item.path() != swept.path()) p.set.seed_name = YamlMap(swept).require("name").as_string();
      for (const ParsedSceneSet& q : sets)
        if (q.set.name == p.set.name)
          YamlMap(item).get("name")->fail("duplicate scene set name (also " + q.where.path() + ")");
      sets.push_back(std::move(p));
    }
  }

  const YamlValue variants_v = top.require("variants");
  const std::vector<YamlValue> listed_variants = variants_v.elements();
  if (listed_variants.empty()) variants_v.fail("must list at least one variant");
  std::vector<YamlValue> variant_items;
  for (const YamlValue& swept : listed_variants)
    for (SweepPoint& point : expand_sweep(swept, kSweepableVariantKeys)) variant_items.push_back(point.item);
  for (std::size_t i = 0; i < variant_items.size(); ++i) {
    VariantSpec v = parse_variant(variant_items[i], registry);
    for (std::size_t j = 0; j < suite.variants.size(); ++j)
      if (suite.variants[j].name == v.name) {
        const YamlValue& item = variant_items[i];
        (item.kind() == YamlKind::kMap ? *YamlMap(item).get("name") : item)
            .fail("duplicate variant name (also " + variant_items[j].path() + ")");
      }
    located(variant_items[i], "invalid variant: ", [&] { v.validate(registry); });
    suite.variants.push_back(std::move(v));
  }

  // The resolved configurations: each set's base, then every variant on it.
  std::optional<PlatformProfile> default_platform;
  for (ParsedSceneSet& p : sets) {
    if (p.set.base.settings.planner_latency == PlannerLatencyMode::kModel && !p.set.base.planner.platform) {
      if (!default_platform)
        located(p.episode ? *p.episode : episode ? *episode : p.where, "planner_latency model: ", [&] {
          default_platform = load_platform_profile(find_platform_profile(kDefaultLatencyPlatform, suite_dir));
        });
      p.set.base.planner.platform = default_platform;
    }
    const YamlValue& planner_at = p.planner ? *p.planner : planner ? *planner : p.where;
    const YamlValue& episode_at = p.episode ? *p.episode : episode ? *episode : p.where;
    const std::string in_set = "in scene set '" + p.set.name + "': ";
    located(planner_at, in_set, [&] { p.set.base.planner.validate(); });
    located(episode_at, in_set, [&] {
      p.set.base.vehicle.validate();
      p.set.base.yaw.validate();
      p.set.base.camera.validate();
      p.set.base.settings.validate();
      p.set.base.validate();
    });
    for (std::size_t i = 0; i < suite.variants.size(); ++i)
      located(variant_items[i], "on scene set '" + p.set.name + "': ",
              [&] { suite.variants[i].apply(p.set.base).validate(); });
    suite.scene_sets.push_back(p.set);
  }
  if (suite.episode_count() > kMaxSuiteEpisodes)
    throw SuiteError(source_name, 0, 0, "scene_sets", "",
                     "the suite has " + std::to_string(suite.episode_count()) + " episodes, more than the limit " +
                         std::to_string(kMaxSuiteEpisodes));
  try {
    suite.validate(registry);  // a final guard; the located checks above should have caught everything
  } catch (const std::invalid_argument& e) {
    throw SuiteError(source_name, 0, 0, "", "", e.what());
  }
  return suite;
}

Suite parse_suite(const std::string& yaml_text, const std::string& source_name) {
  return parse_suite(yaml_text, source_name, make_builtin_strategy_registry());
}

Suite load_suite(const std::string& path, const StrategyRegistry& registry) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SuiteError(path, 0, 0, "", "", "cannot read the suite file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SuiteError(path, 0, 0, "", "", "error while reading the suite file");
  return parse_suite(text.str(), path, registry);
}

Suite load_suite(const std::string& path) { return load_suite(path, make_builtin_strategy_registry()); }

DepthCameraSpec parse_camera_file(const std::string& yaml_text, const std::string& source_name) {
  const YamlValue root = parse_yaml_document(yaml_text, source_name);
  if (root.kind() != YamlKind::kMap) root.fail("must be a mapping of camera keys (width, height, fx, ...)");
  const YamlMap top(root);
  const std::vector<std::string> keys = top.keys();
  const bool nested = keys.size() == 1 && keys[0] == "camera";
  DepthCameraSpec cam;
  const YamlValue section = nested ? *top.get("camera") : root;
  parse_camera(section, cam);
  try {
    cam.validate();
  } catch (const std::invalid_argument& e) {
    section.fail(e.what());
  }
  return cam;
}

DepthCameraSpec load_camera_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SuiteError(path, 0, 0, "", "", "cannot read the camera file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_camera_file(text.str(), path);
}

}  // namespace rappids
