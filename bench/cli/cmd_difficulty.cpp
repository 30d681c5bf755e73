// `rappids-bench difficulty SUITE|RUN_DIR [--out FILE] [--suite FILE] [--threads N]`:
// the difficulty metrics of every scene of a suite (metrics/difficulty/
// scene_difficulty.hpp), one JSON line per (scene set, scene seed), in suite
// order, beside the records (never inside them: episode records stay as they
// are):
//
//   {"schema": "rappids-bench.scene-difficulty.v1", "suite": ..., "scene_set": ...,
//    "scene_seed": ..., "density": ... (null for a mesh scene set), "config": {...}, "metrics": {...}}
//
// Given a run directory, the suite is the file its run.json names (or
// --suite; it must resolve to the run's suite) and the default output is
// RUN_DIR/scenes.jsonl; given a suite file, --out is required. The metrics'
// vehicle and camera come from each scene set's configuration: physical
// radius, planning radius, min_check_distance, the camera's field of view
// and max range. scripts/difficulty_report.py joins the file with the records.
// Exit codes: 0 written; 2 a usage or input error (nothing written).
#include <omp.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/cli/commands.hpp"
#include "bench/harness/replay.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_run.hpp"
#include "metrics/difficulty/scene_difficulty.hpp"
#include "scenes/ground_truth.hpp"

namespace rappids::cli {
namespace {

namespace fs = std::filesystem;

struct DifficultyCliOptions {
  std::string source;
  std::string out;
  std::string suite;
  int threads = 0;
};

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The suite of a run directory, as `gallery` finds it.
Suite suite_of_run(const fs::path& run_dir, const std::string& suite_override) {
  nlohmann::json run = read_run_json(run_dir);
  if (!run.contains("suite") || !run["suite"].is_object())
    throw InputError(run_dir.string() + "/run.json has no resolved suite");
  std::string file = !suite_override.empty() ? suite_override : run["suite"].value("source", std::string());
  if (suite_override.empty() && !file.empty() && fs::path(file).is_relative() && !fs::is_regular_file(file) &&
      fs::is_regular_file(fs::absolute(run_dir).parent_path() / file))
    file = (fs::absolute(run_dir).parent_path() / file).string();
  if (file.empty() || !fs::is_regular_file(file))
    throw InputError("the run's suite file '" + file + "' does not exist: give --suite FILE");
  Suite suite = load_suite(file);
  if (const auto d = suite_difference(run["suite"], suite.to_json()))
    throw InputError(file + " does not resolve to the suite of " + run_dir.string() + ": first difference at suite" +
                     d->path + ": recorded " + short_json(d->a) + ", here " + short_json(d->b));
  return suite;
}

DifficultyConfig config_for_set(const Suite& suite, std::size_t set) {
  const EpisodeConfig c = suite.config_for(0, set);
  DifficultyConfig d;
  d.physical_radius = c.settings.physical_radius_m;
  const PinholeIntrinsics& K = c.camera.intrinsics;
  d.view.tan_half_h = 0.5 * K.width / K.fx;
  d.view.tan_half_v = 0.5 * K.height / K.fy;
  d.view.radius = c.planner.collision.planning_radius;
  d.view.near = c.planner.collision.min_check_distance;
  d.view.range = K.max_range;
  d.range = K.max_range;
  return d;
}

int run_difficulty(const DifficultyCliOptions& o) {
  Suite suite;
  fs::path out = o.out;
  try {
    if (fs::is_directory(o.source)) {
      suite = suite_of_run(o.source, o.suite);
      if (out.empty()) out = fs::path(o.source) / "scenes.jsonl";
    } else if (fs::is_regular_file(o.source)) {
      if (!o.suite.empty()) throw InputError("--suite is for a run directory; " + o.source + " is a suite file");
      suite = load_suite(o.source);
      if (out.empty()) throw InputError("--out FILE is required with a suite file");
    } else {
      throw InputError(o.source + " is neither a suite file nor a run directory");
    }
    if (fs::is_directory(out)) throw InputError("--out " + out.string() + " is a directory");
  } catch (const std::exception& e) {
    std::cerr << "rappids-bench difficulty: error: " << e.what() << "\n";
    return 2;
  }
  struct Scene {
    std::size_t set;
    std::uint64_t seed;
  };
  std::vector<Scene> scenes;
  for (std::size_t s = 0; s < suite.scene_sets.size(); ++s)
    for (std::uint64_t k = 0; k < suite.scene_sets[s].seeds; ++k) scenes.push_back({s, suite.scene_sets[s].first_seed + k});
  std::vector<std::string> lines(scenes.size());
  std::vector<std::string> errors(scenes.size());
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    try {
      const SuiteSceneSet& set = suite.scene_sets[scenes[i].set];
      const Forest forest = suite.scene(scenes[i].set, scenes[i].seed);  // a forest or a mesh scene
      const GroundTruth truth{forest.geometry};
      const DifficultyConfig cfg = config_for_set(suite, scenes[i].set);
      nlohmann::json line{{"schema", "rappids-bench.scene-difficulty.v1"},
                          {"suite", suite.name},
                          {"scene_set", set.name},
                          {"scene_seed", scenes[i].seed},
                          {"density", set.mesh ? nlohmann::json(nullptr) : nlohmann::json(set.spec.density)},
                          {"config", difficulty_config_json(cfg)},
                          {"metrics", difficulty_json(scene_difficulty(truth, forest.mission, cfg))}};
      lines[i] = line.dump();
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (!errors[i].empty()) {
      std::cerr << "rappids-bench difficulty: error: " << suite.scene_sets[scenes[i].set].name << "/s" << scenes[i].seed
                << ": " << errors[i] << "\n";
      return 2;
    }
  }
  const fs::path tmp = out.string() + ".tmp";
  {
    std::ofstream f(tmp);
    for (const auto& l : lines) f << l << "\n";
    if (!f) {
      std::cerr << "rappids-bench difficulty: error: cannot write " << tmp.string() << "\n";
      return 2;
    }
  }
  fs::rename(tmp, out);
  std::cout << "difficulty: " << scenes.size() << " scenes -> " << out.string() << "\n";
  return 0;
}

}  // namespace

void add_difficulty_command(CLI::App& app, const std::string& /*command_line*/) {
  auto o = std::make_shared<DifficultyCliOptions>();
  auto* sub = app.add_subcommand(
      "difficulty", "scene difficulty metrics of every scene of a suite or run, one JSON line per scene "
                    "(scripts/difficulty_report.py joins them with the records)");
  sub->add_option("source", o->source, "a suite file, or a run directory (run.json names its suite)")->required();
  sub->add_option("--out", o->out, "output file (default RUN_DIR/scenes.jsonl; required for a suite file)")
      ->check(kNotEmpty);
  sub->add_option("--suite", o->suite, "a run directory's suite file (default: the file run.json names)");
  sub->add_option("--threads", o->threads, "scenes in parallel; 0 = all cores")->capture_default_str();
  sub->callback([o] {
    const int code = run_difficulty(*o);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace rappids::cli
