#pragma once
// Suites: a YAML file naming scene sets (forest families x seed ranges),
// planner variants and the episode and planner settings, resolved into a
// deterministic list of episodes. Shipped suites live in bench/suites/.
//
// ---------------------------------------------------------------------------
// File format (every key optional unless marked "required"; SI units)
//
//   suite: smoke                # required: name ([A-Za-z0-9][A-Za-z0-9_.+-]*)
//   description: "..."          # free text, copied into provenance
//   seed: 1                     # suite seed (integer >= 0), default 1
//   scene_sets:                 # required, non-empty list
//     - name: sparse            # required, unique, same characters as `suite`
//       family: sparse          # ForestSpec preset: sparse | medium | dense (default medium)
//       density: 0.05           # trees per m^2, overrides the family's (>= 0)
//       spec: {rough_ground: true, length: 20}  # ForestSpec overrides, keys as
//                               # forest_spec_to_json (ranges as [min, max])
//       seeds: 4                # required: number of scene seeds (>= 1) ...
//       first_seed: 1           # ... first_seed, first_seed+1, ... (default 1)
//       episodes_per_scene: 1   # episodes per scene and variant (>= 1, default 1)
//       episode: {...}          # overrides of the suite's `episode` for this set
//       planner: {...}          # overrides of the suite's `planner` for this set
//       sweep: {density: [0.05, 0.1], planner.max_model_time_s: [0.001, 0.002]}
//                               # a grid of sets, one per combination, named
//                               # <name>.<leaf>-<value>...; every grid point flies this
//                               # set's seeds (paired); see suite_sweep.hpp. Variant
//                               # definitions take a sweep too: {name: paper, base: paper,
//                               # sweep: {v_max: [2, 4]}} -> paper.v_max-2, paper.v_max-4
//     - name: yard              # a mesh scene set (scenes/mesh_scene.hpp) instead of
//       mesh:                   # family/density/spec/seeds: its scenes are files x missions,
//         path: meshes/yard.obj # scene seeds first_seed .. (a file, or a directory of mesh
//                               # files; relative to the suite file's folder)
//         unit_m: 1             # metres per file unit (0.01: centimetres)
//         up: z                 # z | y: the file's up axis
//         ground_z: 0           # flat analytic ground z [m, W]
//         area_margin: 5        # flight area: xy box of mesh, start, goal + this [m]
//         missions:             # required, >= 1; [m, W] after unit and up conversion
//           - {start: [0, 0, 1.5], goal: [30, 0, 1.5]}
//       (first_seed, episodes_per_scene, episode, planner as above; episode.goal_distance
//       does not apply, the missions give the goals; every mesh is loaded and checked
//       while the suite is parsed)
//   variants:                   # required, non-empty list; names unique
//     - rappids                 # a predefined variant by name (predefined_variants())
//     - name: my-variant        # or a definition: required name, not a predefined one
//       base: paper             # predefined variant it starts from (default paper)
//       sampler: fov-margin     # a sampler of the StrategyRegistry
//       sampler_params: {margin: 0.15}  # numbers; replace the base's. Changing
//                               # `sampler` without params resets them to the defaults
//       utility: goal-progress  # a utility of the registry
//       utility_params: {}      # as sampler_params
//       acceleration: thrust-command    # imu | thrust-command | truth
//       yaw: goal               # goal | fixed
//       velocity_check: per-axis        # off | per-axis
//       v_max: 3.0              # per-axis speed limit [m/s] (> 0)
//       thrust_adaptation: kv+km        # off | kv | kv+km
//   episode:                    # EpisodeSettings (defaults: the paper's experiment)
//     time_limit_s: 30          # in (0, 3600]
//     goal_distance: 30         # sets ForestSpec.goal_distance of every scene set; a
//                               # set's spec.goal_distance wins over the suite-level one
//                               # (a set may not give both spec.goal_distance and
//                               # episode.goal_distance, nor both density and spec.density)
//     camera_rate_hz: 30        # in (0, control_rate_hz]
//     control_rate_hz: 100      # in (0, 1000]; also sets VehicleConfig.control_dt_s
//     camera_latency_s: 0       # in [0, 1)
//     physical_radius_m: 0.3    stop_planning_radius_m: 1.0   goal_tolerance_m: 1.0
//     goal_speed_mps: 0.5       min_tail_time_s: 0.1          bounds_margin_m: 15
//     record_frames: true       # keep per-frame records
//     planner_latency: model    # none | model | measured: a plan takes effect at image time +
//                               # camera latency + the planner's time (model, the suites'
//                               # default: modelled on planner.platform, deterministic, and
//                               # on kDefaultLatencyPlatform when no platform is given;
//                               # measured: thread CPU time; none: at once, as before issue 14)
//     camera:                   # DepthCameraSpec (default D435i 640x480, noise off)
//       width: 320              # [px]; changing width (height) without fx, cx (fy, cy)
//       height: 240             # rescales those, keeping the field of view
//       fx: 193   fy: 193   cx: 160   cy: 120   # [px]; cx in [0, width], cy in [0, height]
//       min_range: 0.1   max_range: 10          # [m], 0.001 <= min < max <= 65.535
//       noise: stereo           # off | stereo
//       sigma_disparity_px: 0.08   baseline_m: 0.05   dropout_probability: 0.01
//     battery:                  # BatteryParams (default 5 Ah, full)
//       capacity_Ah: 1.0   initial_soc: 0.6       # a sagging battery; soc in (0, 1]
//       internal_resistance_ohm: 0.02   auxiliary_power_W: 20
//   planner:
//     candidates: 1000          # PlannerBudget.max_candidates (in [1, 1e6], or -1 with max_time_s)
//     max_time_s: -1            # wall-clock budget per frame (> 0 makes results timing dependent)
//     max_model_time_s: -1      # modelled-time budget per frame [s] on `platform` (deterministic)
//     platform: xavier          # a platform profile (planners/cost_model.hpp): NAME.json in the
//                               # suite's ../platforms/ or bench/platforms/, or a path ending in .json
//     planning_radius: 0.6   min_check_distance: 1.0              # [m], > 0
//     no_return: free-to-max-range   # | occupied-at-min-range
//     max_pyramids: -1   pixel_buffer: 2.0   fov_clearance: 0.0
//     f_min: 5   f_max: 30   w_max: 20   min_section_time: 0.02  # input limits
//     max_tilt: 0.5             # thrust tilt from vertical [rad] (>= pi: off)
//
// The keys of `episode`, `episode.camera`, `episode.battery` and `planner`
// are the fields of EpisodeSettings, PinholeIntrinsics and DepthNoise,
// BatteryParams, and PlannerBudget, CollisionCheckerConfig and InputLimits
// (plus goal_distance, camera, battery and platform): each struct's
// field_table() (scenes/fields.hpp) names its keys and says what each value
// must be and in which unit, for the parser, validate() and run.json alike;
// the ranges above repeat the tables for the reader.
//
// Scalars follow the YAML 1.2 core schema (yaml_reader.hpp): `off` is a
// string, quoted numbers are strings. Unknown keys, wrong types, impossible
// values, duplicate names and malformed YAML are SuiteErrors naming the file,
// line, key path and value; after parsing, the resolved result (every
// ForestSpec, every variant, every variant x scene-set EpisodeConfig) is
// validated too, so nothing runs until the whole suite is valid.
//
// Resolution. Each scene set's spec: the family preset, then goal_distance
// (suite-level episode, then the set's), then density, then spec. Its base
// configuration: EpisodeConfig{} with the suite-level `episode`/`planner`,
// then the set's. Episode (variant v, set s) runs variants[v].apply(base of s).
//
// Episodes are ordered by scene set, scene seed, episode, variant, so that one
// scene is used by all variants in a row. Key: "<set>/s<scene seed>/e<episode>/<variant>".
// Seeds: the forest depends only on (spec, scene seed); the episode seed (all
// noise and the planner's sampling) is
//   derive_seed({suite seed, fnv1a64(scene set name), scene seed, episode}),
// (for a sweep's grid points, the swept set's name),
// the same for every variant (paired comparisons: every variant sees the same
// scene and the same noise streams).
// ---------------------------------------------------------------------------
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/episode.hpp"
#include "bench/harness/episode_config.hpp"
#include "bench/harness/suite_error.hpp"
#include "bench/harness/variant.hpp"
#include "planners/strategy_registry.hpp"
#include "scenes/forest.hpp"
#include "scenes/forest_spec.hpp"
#include "scenes/mesh_scene.hpp"

#include "scenes/random.hpp"  // fnv1a64

namespace rappids {

/// A family of forests times a range of seeds, fully resolved.
struct SuiteSceneSet {
  std::string name;
  std::string family = "medium";        ///< the ForestSpec preset it started from ("mesh" for a mesh set)
  ForestSpec spec;                      ///< the resolved spec (unused by a mesh set)
  /// A mesh scene set: its scenes are mesh_scene files x missions, scene
  /// seed first_seed + i is scene i (seeds = their count).
  std::optional<MeshSceneSpec> mesh;
  /// The mesh path as the suite file wrote it (mesh->path is resolved
  /// against the suite's folder); to_json writes this one, so the resolved
  /// suite does not depend on where it was read from.
  std::string mesh_path_as_written;
  std::uint64_t first_seed = 1;
  std::uint64_t seeds = 1;              ///< scene seeds first_seed .. first_seed + seeds - 1
  std::uint64_t episodes_per_scene = 1;
  EpisodeConfig base;                   ///< before a variant is applied
  /// The name its episode seeds derive from; empty: `name`. A sweep's grid
  /// points (suite_sweep.hpp) carry the swept set's name, so that they fly
  /// the same seeds (paired).
  std::string seed_name;
  const std::string& seed_source() const { return seed_name.empty() ? name : seed_name; }
};

/// An episode's key: "<set>/s<scene_seed>/e<episode>/<variant>" (the one
/// place the format is written; run, merge and replay all use it).
std::string episode_key(const std::string& scene_set, std::uint64_t scene_seed, std::uint64_t episode,
                        const std::string& variant);

/// One episode of a suite.
struct SuiteEpisode {
  std::string key;                      ///< "<set>/s<scene_seed>/e<episode>/<variant>", unique
  std::size_t variant_index = 0;
  std::size_t scene_set_index = 0;
  std::uint64_t scene_seed = 0;
  std::uint64_t episode = 0;            ///< 0 .. episodes_per_scene - 1
  std::uint64_t episode_seed = 0;       ///< independent of the variant
};

struct Suite {
  std::string name;
  std::string description;
  std::string source;                   ///< the file (or source name) it was parsed from
  std::uint64_t seed = 1;
  std::vector<SuiteSceneSet> scene_sets;
  std::vector<VariantSpec> variants;

  /// Number of episodes (without building the list).
  std::size_t episode_count() const;
  /// All episodes in the deterministic order described above.
  std::vector<SuiteEpisode> episodes() const;
  /// The configuration episode (variant, scene set) runs with; std::out_of_range for bad indices.
  EpisodeConfig config_for(std::size_t variant_index, std::size_t scene_set_index) const;
  /// The scene set's resolved spec; std::out_of_range for a bad index.
  ForestSpec spec_for(std::size_t scene_set_index) const;
  /// The scene an episode of the set flies: generate_forest(spec, seed), or
  /// a mesh set's scene seed - first_seed (load_mesh_scene). std::out_of_range
  /// for a bad index or a seed outside the set.
  Forest scene(std::size_t scene_set_index, std::uint64_t scene_seed) const;
  /// derive_seed({seed, fnv1a64(scene set seed_source()), scene_seed, episode}).
  std::uint64_t episode_seed(std::size_t scene_set_index, std::uint64_t scene_seed, std::uint64_t episode) const;
  /// The identity copied into the episode's record.
  EpisodeIdentity identity(const SuiteEpisode& e) const;

  /// Structural and resolved checks (names, counts, every spec, variant and
  /// variant x scene-set configuration); throws std::invalid_argument. The
  /// parser runs it too (after its own, located checks).
  void validate(const StrategyRegistry& registry) const;

  /// The full resolved configuration, for provenance.
  nlohmann::json to_json() const;
};

/// The platform a suite's planner latency is modelled on when it asks for
/// (or defaults to) `planner_latency: model` and names no planner.platform:
/// the paper's companion computer (bench/platforms/xavier.json).
inline constexpr const char* kDefaultLatencyPlatform = "xavier";

/// Whether `name` may name a suite, scene set or variant: [A-Za-z0-9][A-Za-z0-9_.+-]*
/// (no '/', which separates the parts of episode keys).
bool is_valid_suite_name(std::string_view name);
/// Upper bound on Suite::episode_count() (a guard against typos such as seeds: 1e9).
inline constexpr std::size_t kMaxSuiteEpisodes = 10'000'000;

/// Parses and validates a suite; `source_name` names it in errors. Strategy
/// names are checked against `registry` (the built-in one if omitted).
Suite parse_suite(const std::string& yaml_text, const std::string& source_name, const StrategyRegistry& registry);
Suite parse_suite(const std::string& yaml_text, const std::string& source_name);
/// Reads and parses a suite file (SuiteError if it cannot be read).
Suite load_suite(const std::string& path, const StrategyRegistry& registry);
Suite load_suite(const std::string& path);

/// A camera file (`render --camera`): the keys of a suite's
/// `episode.camera` section (width, height, fx, fy, cx, cy, min_range,
/// max_range, noise, ...; same rules and defaults), either at the top level
/// or under a single key `camera`. Errors are SuiteErrors naming the file,
/// line and key; the result is validated.
DepthCameraSpec parse_camera_file(const std::string& yaml_text, const std::string& source_name);
DepthCameraSpec load_camera_file(const std::string& path);

}  // namespace rappids
