// `rappids-bench replay SUITE KEY... --out DIR [--frames] [--compare RUN_DIR]`:
// reruns chosen episodes of a suite exactly as `run` flies them
// (run_suite_episode), writes each as an episode file like `fly`'s (for
// scripts/plot_flight.py) and optionally compares it with a recorded run.
//
// Exit codes: 0 every replayed episode matches (or nothing was compared),
// 1 some episode differs from its recorded record, 2 a usage or input error
// (nothing runs: the suite, keys, directories and recorded run are checked
// first) or an output that cannot be written. Malformed options (unknown
// flag, non-number) get CLI11's own codes.
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.hpp"
#include "bench/harness/episode_file.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/replay.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_episode.hpp"
#include "bench/harness/suite_run.hpp"
#include "metrics/records.hpp"
#include "scenes/forest_generator.hpp"

namespace rappids::cli {
namespace {

namespace fs = std::filesystem;

struct ReplayCliOptions {
  std::string suite;
  std::vector<std::string> keys;
  std::size_t sample = 0;  ///< used only if --sample was given
  bool sample_given = false;
  std::string out;
  bool frames = false;
  std::string compare;
  int threads = 0;
};

/// A usage or input error (exit code 2).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Everything checked before anything runs.
struct ReplayPlan {
  Suite suite;
  std::vector<SuiteEpisode> episodes;        ///< to replay, in suite order
  fs::path out;
  std::optional<fs::path> compare_dir;
  std::map<std::string, nlohmann::json> recorded;  ///< key -> recorded record (with --compare)
};

// "unknown key" help: the valid keys sharing the longest prefix with `key`.
std::string similar_keys(const std::vector<SuiteEpisode>& all, const std::string& key) {
  std::size_t best = 0;
  for (const auto& e : all)
    best = std::max<std::size_t>(best, std::mismatch(key.begin(), key.end(), e.key.begin(), e.key.end()).first -
                                           key.begin());
  std::string out;
  int listed = 0;
  for (const auto& e : all) {
    const auto lcp = static_cast<std::size_t>(
        std::mismatch(key.begin(), key.end(), e.key.begin(), e.key.end()).first - key.begin());
    if (lcp != best) continue;
    out += (listed ? ", " : "") + e.key;
    if (++listed == 4) break;
  }
  return out;
}

std::vector<SuiteEpisode> select_episodes(const ReplayCliOptions& o, const Suite& suite) {
  if (o.sample_given && !o.keys.empty()) throw InputError("give episode keys or --sample N, not both");
  if (o.sample_given) {
    try {
      return sample_suite_episodes(suite, o.sample);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--sample: ") + e.what());
    }
  }
  if (o.keys.empty())
    throw InputError("no episodes chosen: give episode keys (<set>/s<seed>/e<episode>/<variant>) or --sample N");
  const std::vector<SuiteEpisode> all = suite.episodes();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < all.size(); ++i) index.emplace(all[i].key, i);
  std::set<std::size_t> chosen;
  for (const std::string& key : o.keys) {
    const auto it = index.find(key);
    if (it == index.end())
      throw InputError("suite '" + suite.name + "' has no episode '" + key +
                       "' (keys are <set>/s<seed>/e<episode>/<variant>, e.g. " + similar_keys(all, key) + "; " +
                       std::to_string(all.size()) + " in all)");
    if (!chosen.insert(it->second).second) throw InputError("episode '" + key + "' given twice");
  }
  std::vector<SuiteEpisode> out;
  for (const std::size_t i : chosen) out.push_back(all[i]);
  return out;
}

ReplayPlan make_plan(const ReplayCliOptions& o, const StrategyRegistry& registry) {
  if (o.suite.empty()) throw InputError("a suite file is required");
  if (o.out.empty()) throw InputError("--out DIR is required");
  if (o.threads < 0) throw InputError("--threads must be >= 0, got " + std::to_string(o.threads));
  ReplayPlan plan{load_suite(o.suite, registry), {}, o.out, {}, {}};
  plan.episodes = select_episodes(o, plan.suite);
  if (fs::exists(plan.out) && !fs::is_directory(plan.out))
    throw InputError("--out " + plan.out.string() + " exists and is not a directory");

  if (!o.compare.empty()) {
    const fs::path dir(o.compare);
    if (!fs::is_directory(dir)) throw InputError("--compare " + dir.string() + " is not a directory");
    const nlohmann::json run = read_run_json(dir);
    if (!run.contains("suite")) throw InputError(dir.string() + "/run.json has no resolved suite");
    if (const auto d = suite_difference(run.at("suite"), plan.suite.to_json()))
      throw InputError(dir.string() + " is a run of a different suite configuration than " + o.suite +
                       ": first difference at suite" + d->path + ": recorded " + short_json(d->a) + ", here " +
                       short_json(d->b));
    std::set<std::string> wanted;
    for (const auto& e : plan.episodes) wanted.insert(e.key);
    plan.recorded = read_run_records(dir, wanted);
    for (const auto& e : plan.episodes)
      if (!plan.recorded.count(e.key))
        throw InputError(dir.string() + " holds no record of episode '" + e.key +
                         "' (an unfinished run or a shard of it?)");
    plan.compare_dir = dir;
  }
  return plan;
}

/// A replayed episode: its record as stored (JSON round trip) and its frames.
struct Replayed {
  nlohmann::json record;
  std::vector<FrameRecord> frames;
};

std::vector<Replayed> replay_all(const ReplayPlan& plan, const StrategyRegistry& registry, bool force_frames,
                                 int threads) {
  std::vector<Replayed> out(plan.episodes.size());
  const auto n = static_cast<std::ptrdiff_t>(plan.episodes.size());
  // As the batch runner does: an episode that throws becomes an error record.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_num_procs())
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const SuiteEpisode& e = plan.episodes[static_cast<std::size_t>(i)];
    Replayed& r = out[static_cast<std::size_t>(i)];
    try {
      EpisodeOutput o = run_suite_episode(plan.suite, e, registry, force_frames);
      r.record = to_json(o.record);
      r.frames = std::move(o.record.frames);
    } catch (const std::exception& ex) {
      r.record = suite_episode_error_record(plan.suite, e, ex.what());
    }
    r.record["key"] = e.key;
    r.record = nlohmann::json::parse(r.record.dump());  // compare what a run file would hold
  }
  return out;
}

int replay_and_compare(const ReplayPlan& plan, const StrategyRegistry& registry, const ReplayCliOptions& o,
                       const std::string& command_line) {
  const std::vector<Replayed> replayed = replay_all(plan, registry, o.frames, o.threads);
  std::size_t matches = 0, diffs = 0;
  for (std::size_t i = 0; i < plan.episodes.size(); ++i) {
    const SuiteEpisode& e = plan.episodes[i];
    const Replayed& r = replayed[i];
    const SuiteSceneSet& set = plan.suite.scene_sets[e.scene_set_index];
    EpisodeConfig config = plan.suite.config_for(e.variant_index, e.scene_set_index);
    // The recorded run kept frames iff the suite says so (its suite equals this one).
    const bool compare_frames = config.settings.record_frames;
    if (o.frames) config.settings.record_frames = true;

    const Forest forest = plan.suite.scene(e.scene_set_index, e.scene_seed);
    const EpisodeScene scene = episode_scene_of(set, e.scene_seed);
    nlohmann::json doc = episode_file_json(command_line, scene,
                                           plan.suite.variants[e.variant_index], config, forest, r.record);
    doc["suite"] = {{"name", plan.suite.name},   {"source", plan.suite.source},   {"key", e.key},
                    {"scene_set", set.name},     {"episode_seed", e.episode_seed}};
    std::string status = "ran  ";
    std::string detail;
    if (plan.compare_dir) {
      auto [recorded, replayed] = comparable_views(plan.recorded.at(e.key), r.record);
      if (!compare_frames) {
        recorded.erase("frames");
        replayed.erase("frames");
      }
      const auto d = first_difference(recorded, replayed);
      doc["replay"] = {{"compared_to", plan.compare_dir->string()},
                       {"frames_compared", compare_frames},
                       {"match", !d.has_value()}};
      if (d) {
        ++diffs;
        status = "DIFF ";
        detail = "\n      first difference at " + (d->path.empty() ? std::string("/") : d->path) + ": recorded " +
                 short_json(d->a) + ", replayed " + short_json(d->b);
        doc["replay"]["difference"] = {{"path", d->path}, {"recorded", d->a ? *d->a : nullptr},
                                       {"replayed", d->b ? *d->b : nullptr}};
      } else {
        ++matches;
        status = "MATCH";
      }
    }
    const fs::path file = plan.out / (episode_file_stem(e.key) + ".json");
    write_text_file_atomic(file.string(), doc.dump() + "\n");
    if (!r.frames.empty())
      write_path_map_png(plan.out / (episode_file_stem(e.key) + ".path_map.png"), forest, r.frames,
                         scene.clearing_radius());
    std::cout << status << " " << e.key << " (" << r.record.value("end", "?");
    if (r.record.value("end_time_s", nlohmann::json()).is_number())
      std::cout << " at " << r.record["end_time_s"].get<double>() << " s";
    std::cout << ") -> " << file.string() << detail << "\n";
  }
  std::cout << "replay: " << plan.suite.name << ": " << plan.episodes.size() << " episodes";
  if (plan.compare_dir)
    std::cout << ", " << matches << " match, " << diffs << " differ from " << plan.compare_dir->string();
  std::cout << " -> " << plan.out.string() << "\n";
  return diffs > 0 ? 1 : 0;
}

int run_replay(const ReplayCliOptions& o, const std::string& command_line) {
  const StrategyRegistry registry = make_builtin_strategy_registry();
  ReplayPlan plan;
  try {
    plan = make_plan(o, registry);
    fs::create_directories(plan.out);
  } catch (const std::exception& e) {
    std::cerr << "rappids-bench replay: error: " << e.what() << "\n";
    return 2;
  }

  try {
    return replay_and_compare(plan, registry, o, command_line);
  } catch (const std::exception& e) {  // e.g. the output cannot be written: nothing was checked
    std::cerr << "rappids-bench replay: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

void add_replay_command(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<ReplayCliOptions>();
  auto* sub = app.add_subcommand(
      "replay", "rerun chosen episodes of a suite exactly as `run` does, write them as episode files "
                "(scripts/plot_flight.py), optionally compare them with a recorded run (exit 1 if any differs)");
  sub->add_option("suite", o->suite, "suite file (YAML), e.g. bench/suites/smoke.yaml");
  sub->add_option("keys", o->keys, "episode keys <set>/s<scene seed>/e<episode>/<variant>, e.g. sparse/s1/e0/paper");
  auto* sample = sub->add_option(
      "--sample", o->sample,
      "instead of keys: N episodes spread over the variants and scene sets (rule: bench/harness/replay.hpp)");
  sub->add_option("--out", o->out, "output directory (required; created if missing; per-key files overwritten)")->check(kNotEmpty);
  sub->add_flag("--frames", o->frames, "record per-frame logs even if the suite does not");
  sub->add_option("--compare", o->compare,
                  "run directory to compare with (run.json + episodes.jsonl or episodes.jsonl.gz)");
  sub->add_option("--threads", o->threads, "episodes in parallel; 0 = all cores")->capture_default_str();
  sub->callback([o, sample, &command_line] {
    o->sample_given = sample->count() > 0;
    const int code = run_replay(*o, command_line);
    if (code != 0) throw CLI::RuntimeError(code);  // main returns it without a message
  });
}

}  // namespace rappids::cli
