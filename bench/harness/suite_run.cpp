#include "bench/harness/suite_run.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

#include "bench/harness/jsonl_file.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/replay.hpp"
#include "bench/harness/run_lock.hpp"
#include "bench/harness/suite_episode.hpp"
#include "metrics/difficulty_summary.hpp"
#include "metrics/record_lines.hpp"
#include "metrics/records.hpp"
#include "metrics/report.hpp"
#include "metrics/summary.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;
constexpr const char* kRunSchema = "rappids-bench.run.v1";

fs::path episodes_path(const fs::path& dir) { return dir / "episodes.jsonl"; }
fs::path run_json_path(const fs::path& dir) { return dir / "run.json"; }

nlohmann::json read_json_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

bool holds_records(const fs::path& file) {
  std::error_code ec;
  return fs::exists(file, ec) && fs::file_size(file, ec) > 0;
}

/// The provenance fields that decide how episodes behave: a resumed run must
/// be built from the same commit with the same compiler and flags.
constexpr const char* kBuildFields[] = {"git_commit", "compiler", "compiler_flags", "build_type"};

/// "git_commit: a there, b here; ..." for the build fields that differ, or "".
std::string build_difference(const nlohmann::json& recorded, const nlohmann::json& current) {
  std::string out;
  for (const char* f : kBuildFields) {
    const nlohmann::json a = recorded.is_object() ? recorded.value(f, nlohmann::json()) : nlohmann::json();
    const nlohmann::json b = current.value(f, nlohmann::json());
    if (a != b) out += std::string(out.empty() ? "" : "; ") + f + ": " + short_json(a, 60) + " there, " + short_json(b, 60) + " here";
  }
  return out;
}

}  // namespace

nlohmann::json deterministic_view(nlohmann::json record) {
  record.erase("latency_cpu_s");
  record.erase("planner_stage_wall_s");
  if (record.contains("frames")) {
    for (auto& f : record["frames"]) {
      f.erase("latency_cpu_s");
      f.erase("latency_wall_s");
    }
  }
  return record;
}

std::pair<nlohmann::json, nlohmann::json> comparable_views(nlohmann::json a, nlohmann::json b) {
  const auto v1 = [](const nlohmann::json& r) {
    return r.is_object() && r.value("schema", std::string()) == kEpisodeSchemaV1;
  };
  if (v1(a) || v1(b)) {
    for (nlohmann::json* r : {&a, &b}) {
      if (!r->is_object()) continue;
      for (const char* key : {"schema", "cause", "collision", "timeout"}) r->erase(key);
    }
  }
  return {deterministic_view(std::move(a)), deterministic_view(std::move(b))};
}

BatchStats run_suite(const Suite& suite, const StrategyRegistry& registry, const RunOptions& options) {
  options.shard.validate();
  if (options.out_dir.empty()) throw std::invalid_argument("run: an output directory is required");
  const std::vector<SuiteEpisode> episodes = suite.episodes();
  nlohmann::json run = {{"schema", kRunSchema},
                        {"suite", suite.to_json()},
                        {"shard", options.shard.to_string()},
                        {"episodes_total", episodes.size()}};
  // Held until the run ends: no other process writes this directory meanwhile.
  const RunDirectoryLock lock(options.out_dir);
  const fs::path run_json = run_json_path(options.out_dir);
  const nlohmann::json invocation_provenance = provenance(options.command_line);
  run["provenance"] = invocation_provenance;
  run["threads"] = options.threads;
  run["invocations"] = nlohmann::json::array();
  if (!fs::exists(run_json) && holds_records(episodes_path(options.out_dir)))
    throw std::runtime_error(options.out_dir.string() + " holds episode records but no run.json, so what ran them is "
                             "unknown; resuming could mix two configurations: choose another --out");
  if (fs::exists(run_json)) {
    if (!options.resume)
      throw std::runtime_error(options.out_dir.string() +
                               " holds a run already: pass --resume to finish it, or choose another --out");
    const nlohmann::json old = read_json_file(run_json);
    if (const auto d = suite_difference(old.value("suite", nlohmann::json()), run["suite"]))
      throw std::runtime_error(options.out_dir.string() + " holds a run of a different suite configuration (" +
                               d->path + ": " + short_json(d->a) + " there, " + short_json(d->b) +
                               " here); choose another --out");
    if (old.value("shard", "") != run["shard"])
      throw std::runtime_error(options.out_dir.string() + " holds shard " + old.value("shard", "?") +
                               ", not " + options.shard.to_string());
    const std::string build = build_difference(old.value("provenance", nlohmann::json()), invocation_provenance);
    if (!build.empty()) {
      if (!options.allow_different_build)
        throw std::runtime_error(options.out_dir.string() + " was started by a different build (" + build +
                                 "); its episodes may behave differently from this one's. Pass "
                                 "--allow-different-build to mix them anyway, or choose another --out");
      std::fprintf(stderr, "run: warning: resuming %s with a different build (%s)\n", options.out_dir.string().c_str(),
                   build.c_str());
    }
    // A resumed run keeps the provenance of the invocation that started it
    // and lists every invocation.
    if (old.contains("provenance")) run["provenance"] = old["provenance"];
    if (old.contains("threads")) run["threads"] = old["threads"];
    if (old.contains("invocations") && old["invocations"].is_array()) run["invocations"] = old["invocations"];
  }
  run["invocations"].push_back({{"provenance", invocation_provenance},
                                {"threads", options.threads},
                                {"finished", false}});
  if (options.allow_different_build) run["invocations"].back()["allow_different_build"] = true;
  write_text_file_atomic(run_json.string(), run.dump(2) + "\n");

  BatchWork work;
  for (const SuiteEpisode& e : episodes) work.keys.push_back(e.key);
  work.run = [&](std::size_t i) { return to_json(run_suite_episode(suite, episodes[i], registry).record); };
  work.error_record = [&](std::size_t i, const std::string& message) {
    return suite_episode_error_record(suite, episodes[i], message);
  };
  work.success = [](const nlohmann::json& r) { return r.value("end", "") == "reached"; };
  work.is_error = [](const nlohmann::json& r) { return r.value("end", "") == "error"; };

  BatchOptions batch;
  batch.threads = options.threads;
  batch.out_file = episodes_path(options.out_dir);
  batch.resume = options.resume;
  batch.shard = options.shard;
  batch.progress = options.progress;
  const BatchStats stats = run_batch(work, batch);
  run["invocations"].back().update({{"finished", true},
                                    {"episodes_run", stats.ran},
                                    {"episodes_resumed", stats.skipped},
                                    {"errors_retried", stats.retried},
                                    {"errors", stats.errors},
                                    {"wall_s", stats.wall_s}});
  write_text_file_atomic(run_json.string(), run.dump(2) + "\n");

  // The shard is complete: make the file canonical (sorted by key) and report.
  sort_jsonl_by_key(batch.out_file);
  write_run_reports(options.out_dir);
  return stats;
}

nlohmann::json read_run_json(const fs::path& dir) {
  nlohmann::json run = read_json_file(run_json_path(dir));
  if (!run.is_object() || run.value("schema", "") != kRunSchema)
    throw std::runtime_error("'" + run_json_path(dir).string() + "' is not a rappids-bench run");
  return run;
}

void write_run_reports(const fs::path& dir) {
  const nlohmann::json run = read_run_json(dir);
  const std::vector<EpisodeRecord> episodes = read_episode_records(episodes_path(dir));
  std::set<std::string> variants;
  for (const auto& e : episodes) variants.insert(e.variant);
  SummaryOptions options;
  if (variants.count("paper")) options.baseline = "paper";
  const Summary summary = summarize(episodes, options);
  nlohmann::json prov = {{"run", run.value("provenance", nlohmann::json::object())},
                         {"suite", run.at("suite").value("suite", "")},
                         {"shard", run.value("shard", "")},
                         {"episodes", episodes.size()},
                         {"episodes_total", run.value("episodes_total", 0)},
                         {"report", provenance("report")}};
  // `rappids-bench difficulty RUN_DIR` writes scenes.jsonl beside the records:
  // the tables then show success by difficulty (without it, nothing changes).
  std::optional<DifficultySummary> difficulty;
  if (const fs::path scenes = dir / "scenes.jsonl"; fs::exists(scenes))
    difficulty = summarize_difficulty(episodes, read_scene_difficulty(scenes));
  write_reports(dir, summary, prov, difficulty ? &*difficulty : nullptr);
  write_frames_csv_gz(dir / "frames.csv.gz", episodes);
}

std::vector<std::string> suite_episode_keys(const nlohmann::json& suite) {
  std::vector<std::string> keys;
  const nlohmann::json& variants = suite.at("variants");
  for (const nlohmann::json& set : suite.at("scene_sets")) {
    const std::string name = set.at("name").get<std::string>();
    const auto first = set.at("first_seed").get<std::uint64_t>(), seeds = set.at("seeds").get<std::uint64_t>();
    const auto per_scene = set.at("episodes_per_scene").get<std::uint64_t>();
    if (seeds * per_scene * variants.size() > kMaxSuiteEpisodes)
      throw std::runtime_error("scene set '" + name + "' has more episodes than the limit");
    for (std::uint64_t k = 0; k < seeds; ++k)
      for (std::uint64_t e = 0; e < per_scene; ++e)
        for (const nlohmann::json& v : variants)
          keys.push_back(episode_key(name, first + k, e, v.at("name").get<std::string>()));
  }
  return keys;
}

namespace {

/// Whether `dir` holds anything but its lock file.
bool holds_anything(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return false;
  if (!fs::is_directory(dir, ec)) return true;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != kRunLockFile) return true;
  return false;
}

void refuse_existing_output(const fs::path& out_dir) {
  if (holds_anything(out_dir))
    throw std::runtime_error("merge: the output directory " + out_dir.string() +
                             " exists and is not empty; merge writes only into a new or empty directory");
}

std::string key_list(const std::vector<std::string>& keys) {
  std::string out;
  for (std::size_t i = 0; i < keys.size() && i < 5; ++i) out += (i ? ", " : "") + keys[i];
  if (keys.size() > 5) out += ", ... (" + std::to_string(keys.size()) + " in all)";
  return out;
}

}  // namespace

std::size_t merge_runs(const fs::path& out_dir, const std::vector<fs::path>& shard_dirs, const std::string& command_line) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: no shard directories given");
  refuse_existing_output(out_dir);
  // Read and check everything before the output directory is touched.
  nlohmann::json suite;
  std::size_t total = 0;
  std::map<std::string, std::size_t> index_of;  // expected key -> position in the suite's order
  nlohmann::json shards = nlohmann::json::array();
  std::map<std::string, nlohmann::json> by_key;
  for (const fs::path& dir : shard_dirs) {
    const fs::path run_file = run_json_path(dir), records_file = episodes_path(dir);
    const nlohmann::json run = read_run_json(dir);
    ShardSpec shard;
    try {
      shard = ShardSpec::parse(run.at("shard").get<std::string>());
      if (suite.is_null()) {
        suite = run.at("suite");
        total = run.at("episodes_total").get<std::size_t>();
        const std::vector<std::string> keys = suite_episode_keys(suite);
        if (keys.size() != total)
          throw std::runtime_error("episodes_total " + std::to_string(total) + " but its suite has " +
                                   std::to_string(keys.size()) + " episodes");
        for (std::size_t i = 0; i < keys.size(); ++i) index_of.emplace(keys[i], i);
      } else if (const auto d = suite_difference(suite, run.at("suite"))) {
        throw std::runtime_error("ran a different suite configuration (" + d->path + ": " + short_json(d->b) +
                                 " there, " + short_json(d->a) + " in the first shard)");
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error("merge: '" + run_file.string() + "' is not a complete run.json: " + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error("merge: '" + run_file.string() + "': " + e.what());
    }
    shards.push_back({{"dir", dir.string()}, {"shard", shard.to_string()}, {"provenance", run.value("provenance", nlohmann::json())}});
    if (!fs::exists(records_file)) throw std::runtime_error("merge: '" + records_file.string() + "' is missing");
    std::size_t line = 0;
    for (nlohmann::json& r : read_record_lines(records_file)) {
      ++line;
      const std::string where = records_file.string() + ": record " + std::to_string(line);
      if (!r.is_object() || !r.contains("key") || !r["key"].is_string())
        throw std::runtime_error("merge: " + where + " has no \"key\"");
      const std::string key = r["key"].get<std::string>();
      const auto it_index = index_of.find(key);
      if (it_index == index_of.end())
        throw std::runtime_error("merge: " + where + " has key '" + key + "', not an episode of suite '" +
                                 suite.value("suite", "") + "'");
      if (!shard.contains(it_index->second))
        throw std::runtime_error("merge: " + where + " has key '" + key + "', an episode of another shard than " +
                                 shard.to_string());
      try {
        (void)episode_from_json(r);
      } catch (const std::exception& e) {
        throw std::runtime_error("merge: " + where + " ('" + key + "') is not a valid episode record: " + e.what());
      }
      auto [it, inserted] = by_key.emplace(key, r);
      if (!inserted && deterministic_view(it->second) != deterministic_view(r))
        throw std::runtime_error("merge: episode '" + key + "' differs between shards (" + records_file.string() + ")");
    }
  }
  std::vector<std::string> missing;
  for (const auto& [key, i] : index_of)
    if (!by_key.count(key)) missing.push_back(key);
  if (!missing.empty())
    throw std::runtime_error("merge: " + std::to_string(by_key.size()) + " of " + std::to_string(total) +
                             " episodes present, missing " + key_list(missing) +
                             "; run the missing shards (or --resume them) first");
  const RunDirectoryLock lock(out_dir);
  refuse_existing_output(out_dir);  // again, under the lock: no other merge got there first
  nlohmann::json run = {{"schema", kRunSchema},      {"suite", suite},
                        {"shard", "1/1"},            {"episodes_total", total},
                        {"merged_from", shards},     {"provenance", provenance(command_line)}};
  std::vector<nlohmann::json> records;
  records.reserve(by_key.size());
  std::size_t errors = 0;
  for (auto& [key, r] : by_key) {  // std::map: sorted by key
    if (r.value("end", "") == "error") ++errors;
    records.push_back(std::move(r));
  }
  write_jsonl_atomic(episodes_path(out_dir), records);
  write_text_file_atomic(run_json_path(out_dir).string(), run.dump(2) + "\n");
  write_run_reports(out_dir);
  return errors;
}

}  // namespace rappids
