#include "bench/harness/suite_run.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "bench/harness/jsonl_file.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/replay.hpp"
#include "bench/harness/suite_episode.hpp"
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

std::vector<nlohmann::json> sorted_by_key(std::vector<nlohmann::json> records) {
  std::sort(records.begin(), records.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a.at("key").get<std::string>() < b.at("key").get<std::string>();
  });
  return records;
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

BatchStats run_suite(const Suite& suite, const StrategyRegistry& registry, const RunOptions& options) {
  options.shard.validate();
  if (options.out_dir.empty()) throw std::invalid_argument("run: an output directory is required");
  const std::vector<SuiteEpisode> episodes = suite.episodes();
  nlohmann::json run = {{"schema", kRunSchema},
                        {"suite", suite.to_json()},
                        {"shard", options.shard.to_string()},
                        {"episodes_total", episodes.size()}};
  fs::create_directories(options.out_dir);
  const fs::path run_json = run_json_path(options.out_dir);
  const nlohmann::json invocation_provenance = provenance(options.command_line);
  run["provenance"] = invocation_provenance;
  run["threads"] = options.threads;
  run["invocations"] = nlohmann::json::array();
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
    // A resumed run keeps the provenance of the invocation that started it
    // and lists every invocation.
    if (old.contains("provenance")) run["provenance"] = old["provenance"];
    if (old.contains("threads")) run["threads"] = old["threads"];
    if (old.contains("invocations") && old["invocations"].is_array()) run["invocations"] = old["invocations"];
  }
  run["invocations"].push_back({{"provenance", invocation_provenance},
                                {"threads", options.threads},
                                {"finished", false}});
  write_text_file_atomic(run_json.string(), run.dump(2) + "\n");

  BatchWork work;
  for (const SuiteEpisode& e : episodes) work.keys.push_back(e.key);
  work.run = [&](std::size_t i) { return to_json(run_suite_episode(suite, episodes[i], registry).record); };
  work.error_record = [&](std::size_t i, const std::string& message) {
    return suite_episode_error_record(suite, episodes[i], message);
  };
  work.success = [](const nlohmann::json& r) { return r.value("end", "") == "reached"; };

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
                                    {"errors", stats.errors},
                                    {"wall_s", stats.wall_s}});
  write_text_file_atomic(run_json.string(), run.dump(2) + "\n");

  // The shard is complete: make the file canonical (sorted by key) and report.
  write_jsonl_atomic(batch.out_file, sorted_by_key(read_jsonl(batch.out_file)));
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
  const std::vector<EpisodeRecord> episodes = read_json_lines(episodes_path(dir));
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
  write_reports(dir, summary, prov);
  write_frames_csv_gz(dir / "frames.csv.gz", episodes);
}

void merge_runs(const fs::path& out_dir, const std::vector<fs::path>& shard_dirs, const std::string& command_line) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: no shard directories given");
  nlohmann::json suite;
  std::size_t total = 0;
  nlohmann::json shards = nlohmann::json::array();
  std::map<std::string, nlohmann::json> by_key;
  for (const fs::path& dir : shard_dirs) {
    const nlohmann::json run = read_json_file(run_json_path(dir));
    if (suite.is_null()) {
      suite = run.at("suite");
      total = run.at("episodes_total").get<std::size_t>();
    } else if (const auto d = suite_difference(suite, run.at("suite"))) {
      throw std::runtime_error("merge: " + dir.string() + " ran a different suite configuration (" + d->path + ": " +
                               short_json(d->b) + " there, " + short_json(d->a) + " in the first shard)");
    }
    shards.push_back({{"dir", dir.string()}, {"shard", run.value("shard", "")}, {"provenance", run["provenance"]}});
    for (nlohmann::json& r : read_jsonl(episodes_path(dir))) {
      const std::string key = r.at("key");
      auto [it, inserted] = by_key.emplace(key, r);
      if (!inserted && deterministic_view(it->second) != deterministic_view(r))
        throw std::runtime_error("merge: episode '" + key + "' differs between shards");
    }
  }
  if (by_key.size() != total)
    throw std::runtime_error("merge: " + std::to_string(by_key.size()) + " of " + std::to_string(total) +
                             " episodes present; run the missing shards (or --resume them) first");
  fs::create_directories(out_dir);
  nlohmann::json run = {{"schema", kRunSchema},      {"suite", suite},
                        {"shard", "1/1"},            {"episodes_total", total},
                        {"merged_from", shards},     {"provenance", provenance(command_line)}};
  write_text_file_atomic(run_json_path(out_dir).string(), run.dump(2) + "\n");
  std::vector<nlohmann::json> records;
  records.reserve(by_key.size());
  for (auto& [key, r] : by_key) records.push_back(std::move(r));  // std::map: sorted by key
  write_jsonl_atomic(episodes_path(out_dir), records);
  write_run_reports(out_dir);
}

}  // namespace rappids
