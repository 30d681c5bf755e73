#pragma once
// Running a suite into a directory, rebuilding its reports, merging shards.
//
// A run directory holds:
//   run.json         the resolved suite, the shard, the provenance of the
//                    invocation that started the run, and "invocations":
//                    one entry per run/resume (provenance, threads,
//                    episodes run and resumed, errors, wall_s, finished)
//   episodes.jsonl   one EpisodeRecord per line (with its frames), appended
//                    whole as each episode ends; sorted by key once the
//                    shard is complete
//   frames.csv.gz    every frame of every episode (pandas.read_csv reads it)
//   summary.json, summary.csv, tables.md, tables.tex   (metrics/report.hpp)
// Records are deterministic except the measured timings (planner latency,
// planner stage times);
// deterministic_view() strips those for comparisons.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/batch_runner.hpp"
#include "bench/harness/suite.hpp"
#include "planners/strategy_registry.hpp"

namespace rappids {

struct RunOptions {
  std::filesystem::path out_dir;  ///< required
  int threads = 0;                ///< 0 = all cores
  bool resume = false;
  ShardSpec shard;
  bool progress = true;
  std::string command_line;       ///< for provenance
  /// Resume a run started by a different build (commit, compiler, flags or
  /// build type); refused otherwise, since its episodes may behave differently.
  bool allow_different_build = false;
};

/// Runs the shard's episodes of `suite` (resuming if asked), then writes the
/// reports. Holds the directory's lock (run_lock.hpp) throughout. Throws
/// before running anything if another process holds the lock, if the
/// directory belongs to a different suite or shard or (unless
/// allow_different_build) was started by a different build, or if it holds
/// records without a run.json. Error episodes of the directory are run again.
BatchStats run_suite(const Suite& suite, const StrategyRegistry& registry, const RunOptions& options);

/// Rebuilds frames.csv.gz, summary.*, tables.* of a run directory from its
/// episodes.jsonl and run.json alone, and, where the directory holds a
/// scenes.jsonl (`rappids-bench difficulty RUN_DIR`), the tables' difficulty
/// section (metrics/difficulty_summary.hpp; a malformed scenes.jsonl is an
/// error naming its line, and no report file is replaced).
void write_run_reports(const std::filesystem::path& dir);

/// The run.json of a run directory (the resolved suite under "suite"); throws
/// std::runtime_error naming the file if it is missing, not JSON, or not a
/// rappids-bench run.
nlohmann::json read_run_json(const std::filesystem::path& dir);

/// Merges shard directories of one suite into `out_dir`, which must not exist
/// or be empty: the union of their records, sorted by key, with reports;
/// identical to an unsharded run's records (up to timings). Everything is
/// checked before anything is written: throws (naming the file) if the
/// shards ran different suites, a record is not a valid episode record of
/// its shard, overlaps with a different record, or an episode of the suite
/// is missing (by key, not by count). Returns the number of error episodes
/// merged (not results: resume their shard to run them again).
std::size_t merge_runs(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& shard_dirs,
                const std::string& command_line);

/// The episode keys of a resolved suite (run.json "suite", Suite::to_json())
/// in the suite's order: the keys of Suite::episodes().
std::vector<std::string> suite_episode_keys(const nlohmann::json& suite);

/// An episode record without its measured timings.
nlohmann::json deterministic_view(nlohmann::json record);

/// deterministic_view of both records, made comparable across schema
/// versions: when either is of schema v1 (before end causes), the schema
/// tag and the fields v2 added (cause, collision, timeout) are dropped from
/// both, so a v1 recording still checks a v2 replay on everything it holds.
std::pair<nlohmann::json, nlohmann::json> comparable_views(nlohmann::json a, nlohmann::json b);

}  // namespace rappids
