// `rappids-bench fly`: one closed-loop episode from the command line to
// JSON (record, per-frame log, the scene's shapes, provenance) and a map PNG
// of the flown path; scripts/plot_flight.py draws the paper's Fig. 8-11.
// The scene is a forest of the options or a scene of a suite's scene set
// (forest or mesh); with --suite the episode is flown with the set's
// configuration, the suite's variant of that name and the suite's episode
// seed, so that its record is the one `run` writes for
// <set>/s<seed>/e<episode>/<variant> (frames are always kept here).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <sstream>

#include "bench/cli/commands.hpp"
#include "bench/cli/scene_options.hpp"
#include "bench/harness/episode.hpp"
#include "bench/harness/episode_file.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/variant.hpp"

namespace rappids::cli {
namespace {

struct FlyOptions {
  SceneSelection scene;
  std::string variant = "paper";
  std::optional<std::uint64_t> episode_seed;  ///< 0 .. 2^64-1 (a negative value is refused, not wrapped)
  std::uint64_t episode = 0;                  ///< with --suite: the suite's episode index (its seed)
  std::optional<double> time_limit_s;         ///< default 40 s, or the suite's
  std::optional<int> candidates;              ///< default 1000, or the suite's
  std::optional<std::string> noise;           ///< off | stereo; default off, or the suite's
  std::string out = "out/fly";
  std::string command_line;
  CLI::Option* episode_option = nullptr;
};

/// The variant by name: one of the suite's (its own definitions too), else a predefined one.
VariantSpec find_variant(const SelectedScene& scene, const std::string& name) {
  if (scene.suite)
    for (const VariantSpec& v : scene.suite->variants)
      if (v.name == name) return v;
  return predefined_variant(name);
}

void run_fly(const FlyOptions& o) {
  // Resolve and validate everything before running or writing anything.
  if (o.scene.suite.empty() && o.episode_option && o.episode_option->count() > 0)
    throw std::invalid_argument("--episode numbers a suite's episodes: give --suite FILE too");
  const SelectedScene selected = o.scene.resolve();
  if (selected.suite && o.episode >= selected.set().episodes_per_scene)
    throw std::invalid_argument("--episode " + std::to_string(o.episode) + ": scene set '" + selected.name +
                                "' has " + std::to_string(selected.set().episodes_per_scene) +
                                " episode(s) per scene (0 .. " +
                                std::to_string(selected.set().episodes_per_scene - 1) + ")");
  const VariantSpec variant = find_variant(selected, o.variant);
  const StrategyRegistry registry = make_builtin_strategy_registry();
  variant.validate(registry);
  // The base: the suite's scene set's (as `run` flies it), else the defaults; then the options given.
  EpisodeConfig base = selected.suite ? selected.set().base : EpisodeConfig{};
  if (!selected.suite) {
    base.settings.time_limit_s = 40.0;
    base.planner.budget.max_candidates = 1000;
  }
  if (o.time_limit_s) base.settings.time_limit_s = *o.time_limit_s;
  if (o.candidates) base.planner.budget.max_candidates = *o.candidates;
  if (o.noise) {
    if (*o.noise == "stereo") base.camera.noise.kind = DepthNoise::Kind::kStereo;
    else if (*o.noise == "off") base.camera.noise.kind = DepthNoise::Kind::kOff;
    else throw std::invalid_argument("--noise must be off or stereo, got '" + *o.noise + "'");
  }
  EpisodeConfig config = variant.apply(base);
  config.settings.record_frames = true;  // the file is for plots; the record's totals do not depend on it
  config.validate();

  EpisodeIdentity id;
  id.variant = variant.name;
  id.scene_seed = selected.seed;
  if (selected.suite) {  // the identity `run` gives this episode
    id.suite = selected.suite->name;
    id.scene_set = selected.name;
    id.episode = o.episode;
    id.episode_seed = o.episode_seed.value_or(selected.suite->episode_seed(selected.set_index, selected.seed, o.episode));
  } else {
    id.suite = "fly";
    id.scene_set = selected.name;
    id.episode_seed = o.episode_seed.value_or(1);
  }
  const EmbreeDevice device;
  const World world(selected.forest, device);
  const EpisodeOutput out = run_episode(world, config, id, registry);

  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  nlohmann::json j =
      episode_file_json(o.command_line, selected.scene, variant, config, selected.forest, to_json(out.record));
  if (selected.suite)
    j["suite"] = {{"name", selected.suite->name}, {"source", selected.suite->source}, {"scene_set", selected.name},
                  {"key", episode_key(selected.name, selected.seed, o.episode, variant.name)},
                  {"episode_seed", id.episode_seed}};
  write_text_file_atomic((dir / "episode.json").string(), j.dump() + "\n");
  write_path_map_png(dir / "path_map.png", selected.forest, out.record.frames, selected.scene.clearing_radius());

  const EpisodeRecord& r = out.record;
  std::cout << "fly: " << variant.name << " in " << selected.name << " seed " << selected.seed << ": "
            << to_string(r.end) << " at " << r.end_time_s << " s";
  if (!r.end_message.empty()) std::cout << " (" << r.end_message << ")";
  std::cout << "; path " << r.path_length_m << " m, max speed " << r.max_speed_mps << " m/s, min clearance "
            << r.min_clearance_m << " m, planner p50 " << 1e3 * r.latency_cpu_s.p50 << " ms -> " << dir.string()
            << "\n";
}

}  // namespace

void add_fly_command(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<FlyOptions>();
  auto* sub = app.add_subcommand(
      "fly", "fly one closed-loop episode and write it as JSON (plot: scripts/plot_flight.py); with --suite FILE "
             "--set NAME --seed N, the suite's scene (forest or mesh) and settings, as `run` flies them");
  add_scene_selection(sub, o->scene);
  sub->add_option("--variant", o->variant, "planner variant (rappids, paper, rappids+<change>, paper-<change>)")
      ->capture_default_str();
  sub->add_option("--episode-seed", o->episode_seed,
                  "seed of the episode's noise and sampling (0 to 2^64-1; default 1, or with --suite the "
                  "suite's seed of episode --episode)")
      ->check(seed_validator());
  o->episode_option =
      sub->add_option("--episode", o->episode, "with --suite: which of the scene's episodes (its seed), from 0")
          ->capture_default_str();
  sub->add_option("--time-limit", o->time_limit_s, "simulated time limit [s] (default 40, or the suite's)");
  sub->add_option("--candidates", o->candidates, "planner budget: candidates per frame (default 1000, or the suite's)");
  sub->add_option("--noise", o->noise, "depth noise: off | stereo (default off, or the suite's)");
  sub->add_option("--out", o->out, "output directory")->capture_default_str()->check(kNotEmpty);
  sub->callback([o, &command_line] {
    o->command_line = command_line;
    run_fly(*o);
  });
}

}  // namespace rappids::cli
