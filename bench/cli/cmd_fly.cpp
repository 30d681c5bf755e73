// `rappids-bench fly`: one closed-loop episode from the command line to
// JSON (record, per-frame log, the scene's trees, provenance) and a map PNG
// of the flown path; scripts/plot_flight.py draws the paper's Fig. 8-11.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench/cli/commands.hpp"
#include "bench/cli/scene_options.hpp"
#include "bench/harness/episode.hpp"
#include "bench/harness/episode_file.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/variant.hpp"
#include "scenes/forest_generator.hpp"

namespace rappids::cli {
namespace {

struct FlyOptions {
  SceneSelection scene;
  std::string variant = "paper";
  std::uint64_t episode_seed = 1;  ///< 0 .. 2^64-1 (a negative value is refused, not wrapped)
  double time_limit_s = 40.0;
  int candidates = 1000;
  std::string noise = "off";
  std::string out = "out/fly";
  std::string command_line;
};

void run_fly(const FlyOptions& o) {
  // Resolve and validate everything before running or writing anything.
  const ForestSpec spec = o.scene.spec();
  const VariantSpec variant = predefined_variant(o.variant);
  const StrategyRegistry registry = make_builtin_strategy_registry();
  variant.validate(registry);
  EpisodeConfig base;
  base.settings.time_limit_s = o.time_limit_s;
  base.planner.budget.max_candidates = o.candidates;
  if (o.noise == "stereo") base.camera.noise.kind = DepthNoise::Kind::kStereo;
  else if (o.noise != "off") throw std::invalid_argument("--noise must be off or stereo, got '" + o.noise + "'");
  const EpisodeConfig config = variant.apply(base);
  config.validate();

  const EmbreeDevice device;
  const Forest forest = generate_forest(spec, o.scene.seed);
  const World world(forest, device);
  EpisodeIdentity id;
  id.suite = "fly";
  id.variant = variant.name;
  id.scene_set = o.scene.family;
  id.scene_seed = o.scene.seed;
  id.episode_seed = o.episode_seed;
  const EpisodeOutput out = run_episode(world, config, id, registry);

  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  const EpisodeScene scene{o.scene.family, o.scene.seed, spec};
  const nlohmann::json j =
      episode_file_json(o.command_line, scene, variant, config, forest, to_json(out.record));
  write_text_file_atomic((dir / "episode.json").string(), j.dump() + "\n");
  write_path_map_png(dir / "path_map.png", forest, out.record.frames, spec.clearing_radius);

  const EpisodeRecord& r = out.record;
  std::cout << "fly: " << variant.name << " in " << o.scene.family << " seed " << o.scene.seed << ": "
            << to_string(r.end) << " at " << r.end_time_s << " s";
  if (!r.end_message.empty()) std::cout << " (" << r.end_message << ")";
  std::cout << "; path " << r.path_length_m << " m, max speed " << r.max_speed_mps << " m/s, min clearance "
            << r.min_clearance_m << " m, planner p50 " << 1e3 * r.latency_cpu_s.p50 << " ms -> " << dir.string()
            << "\n";
}

}  // namespace

void add_fly_command(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<FlyOptions>();
  auto* sub = app.add_subcommand("fly", "fly one closed-loop episode and write it as JSON (plot: scripts/plot_flight.py)");
  add_scene_selection(sub, o->scene);
  sub->add_option("--variant", o->variant, "planner variant (rappids, paper, rappids+<change>, paper-<change>)")
      ->capture_default_str();
  sub->add_option("--episode-seed", o->episode_seed, "seed of the episode's noise and sampling (0 to 2^64-1)")
      ->check(seed_validator())
      ->capture_default_str();
  sub->add_option("--time-limit", o->time_limit_s, "simulated time limit [s]")->capture_default_str();
  sub->add_option("--candidates", o->candidates, "planner budget: candidates per frame")->capture_default_str();
  sub->add_option("--noise", o->noise, "depth noise: off | stereo")->capture_default_str();
  sub->add_option("--out", o->out, "output directory")->capture_default_str()->check(kNotEmpty);
  sub->callback([o, &command_line] {
    o->command_line = command_line;
    run_fly(*o);
  });
}

}  // namespace rappids::cli
