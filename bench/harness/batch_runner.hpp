#pragma once
// Runs a list of independent jobs (episodes) on OpenMP threads and appends
// each finished record, whole, to a JSON-lines file as soon as it ends.
// Resumable (jobs whose key is already in the file are skipped, none runs
// twice), shardable (--shard K/N), and a job that throws becomes an error
// record, so the run goes on; resume runs error records again. A failed
// write stops the run at once (no record is appended after it; the file
// ends in whole records) and run_batch throws; --resume then finishes it.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/shard.hpp"
#include "metrics/file_write.hpp"

namespace rappids {

struct BatchOptions {
  int threads = 0;                  ///< OpenMP threads; 0 = all cores
  std::filesystem::path out_file;   ///< the JSON-lines file (required)
  bool resume = false;              ///< skip jobs already recorded in out_file
  ShardSpec shard;                  ///< which 1/N of the jobs to run
  bool progress = true;             ///< progress on stderr (bar on a terminal, lines otherwise)
  double progress_interval_s = 10;  ///< seconds between plain progress lines
  WriteFunction write;              ///< how bytes reach out_file (::write if empty; tests inject faults)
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
  /// Whether a record is an error (kept out of the success rate, run again
  /// on resume). Empty: records made by error_record are errors only while
  /// this run lasts, resume keeps every record.
  std::function<bool(const nlohmann::json&)> is_error;
};

struct BatchStats {
  std::size_t in_shard = 0;  ///< jobs of this shard
  std::size_t skipped = 0;   ///< already in the file (resume)
  std::size_t retried = 0;   ///< error records of the file run again (resume)
  std::size_t ran = 0;       ///< run now
  std::size_t errors = 0;    ///< of those, error records
  double wall_s = 0;
};

/// Runs the shard's jobs not yet recorded. Without `resume`, a non-empty
/// out_file is an error (nothing is overwritten). With it, records in the
/// file whose key is not a job of this run are an error too (the file
/// belongs to another suite). Error records (work.is_error) are removed
/// from the file and their jobs run again.
BatchStats run_batch(const BatchWork& work, const BatchOptions& options);

}  // namespace rappids
