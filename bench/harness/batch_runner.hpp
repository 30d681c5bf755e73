#pragma once
// Runs a list of independent jobs (episodes) on OpenMP threads and appends
// each finished record, whole, to a JSON-lines file as soon as it ends.
// Resumable (jobs whose key is already in the file are skipped, none runs
// twice), shardable (--shard K/N), and a job that throws becomes an error
// record, so the run goes on.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/shard.hpp"

namespace rappids {

struct BatchOptions {
  int threads = 0;                  ///< OpenMP threads; 0 = all cores
  std::filesystem::path out_file;   ///< the JSON-lines file (required)
  bool resume = false;              ///< skip jobs already recorded in out_file
  ShardSpec shard;                  ///< which 1/N of the jobs to run
  bool progress = true;             ///< progress on stderr (bar on a terminal, lines otherwise)
  double progress_interval_s = 10;  ///< seconds between plain progress lines
};

/// What the runner needs to know about the work. Records must be JSON
/// objects; the runner sets record["key"] to the job's key.
struct BatchWork {
  std::vector<std::string> keys;  ///< unique, in the run's deterministic order
  /// Runs job i (an index into keys) and returns its record. May throw.
  std::function<nlohmann::json(std::size_t)> run;
  /// The record of job i that threw `message`.
  std::function<nlohmann::json(std::size_t, const std::string& message)> error_record;
  /// Whether a record counts as a success (for the running success rate).
  std::function<bool(const nlohmann::json&)> success;
};

struct BatchStats {
  std::size_t in_shard = 0;  ///< jobs of this shard
  std::size_t skipped = 0;   ///< already in the file (resume)
  std::size_t ran = 0;       ///< run now
  std::size_t errors = 0;    ///< of those, error records
  double wall_s = 0;
};

/// Runs the shard's jobs not yet recorded. Without `resume`, a non-empty
/// out_file is an error (nothing is overwritten). With it, records in the
/// file whose key is not a job of this run are an error too (the file
/// belongs to another suite).
BatchStats run_batch(const BatchWork& work, const BatchOptions& options);

}  // namespace rappids
