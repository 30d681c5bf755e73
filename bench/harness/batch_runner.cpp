#include "bench/harness/batch_runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "bench/harness/jsonl_file.hpp"
#include "metrics/record_lines.hpp"

namespace rappids {
namespace {

using Clock = std::chrono::steady_clock;

/// Progress on stderr: a bar redrawn in place on a terminal, plain lines
/// every `interval_s` seconds otherwise.
class ProgressReporter {
 public:
  ProgressReporter(std::size_t total, bool enabled, double interval_s)
      : total_(total), enabled_(enabled && total > 0), tty_(::isatty(2) == 1), interval_s_(interval_s),
        start_(Clock::now()), last_print_(start_) {}

  void tick(bool success) {
    ++done_;
    if (success) ++successes_;
    if (!enabled_) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_print_).count();
    if (tty_ ? (since < 0.2 && done_ < total_) : (since < interval_s_ && done_ < total_)) return;
    last_print_ = now;
    print(now);
  }

  void finish() {
    if (enabled_ && tty_) std::fputc('\n', stderr);
  }

 private:
  void print(Clock::time_point now) const {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? done_ / elapsed : 0.0;  // episodes per second
    const double eta = rate > 0 ? (total_ - done_) / rate : 0.0;
    const double success = done_ > 0 ? 100.0 * successes_ / done_ : 0.0;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done_ / total_);
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '.');
      std::fprintf(stderr, "\r[%s] %zu/%zu  %.1f ep/min  ETA %.0f s  success %.1f %%   ", bar.c_str(), done_,
                   total_, 60.0 * rate, eta, success);
    } else {
      std::fprintf(stderr, "progress: %zu/%zu episodes, %.1f ep/min, ETA %.0f s, success %.1f %%\n", done_, total_,
                   60.0 * rate, eta, success);
    }
    std::fflush(stderr);
  }

  std::size_t total_;
  bool enabled_, tty_;
  double interval_s_;
  Clock::time_point start_, last_print_;
  std::size_t done_ = 0, successes_ = 0;
};

}  // namespace

BatchStats run_batch(const BatchWork& work, const BatchOptions& options) {
  options.shard.validate();
  if (options.out_file.empty()) throw std::invalid_argument("run_batch: out_file is required");
  if (options.threads < 0) throw std::invalid_argument("threads must be >= 0, got " + std::to_string(options.threads));
  std::unordered_map<std::string, std::size_t> index_of;
  for (std::size_t i = 0; i < work.keys.size(); ++i) {
    if (!index_of.emplace(work.keys[i], i).second)
      throw std::invalid_argument("duplicate job key '" + work.keys[i] + "'");
  }

  std::unordered_set<std::string> done;
  std::size_t retried = 0;
  if (options.resume) {
    std::vector<nlohmann::json> kept;
    RecordLinesOptions read;
    read.missing = MissingRecordFile::kEmpty;  // nothing run yet
    read.repair = true;                        // cut a torn last line off before appending
    for (auto& r : read_record_lines(options.out_file, read)) {
      const std::string key = r.value("key", "");
      if (!index_of.count(key))
        throw std::runtime_error(options.out_file.string() + " holds a record with key '" + key +
                                 "' that is not an episode of this run (another suite?)");
      if (work.is_error && work.is_error(r)) {
        ++retried;
        continue;
      }
      if (!done.insert(key).second)
        throw std::runtime_error(options.out_file.string() + " holds two records of '" + key + "'");
      kept.push_back(std::move(r));
    }
    // Error records are not results: drop them, so their jobs run again.
    if (retried > 0) write_jsonl_atomic(options.out_file, kept, options.write);
  } else if (std::filesystem::exists(options.out_file) && std::filesystem::file_size(options.out_file) > 0) {
    throw std::runtime_error(options.out_file.string() +
                             " already holds records: pass --resume to finish that run, or choose another --out");
  }

  BatchStats stats;
  stats.retried = retried;
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < work.keys.size(); ++i) {
    if (!options.shard.contains(i)) continue;
    ++stats.in_shard;
    if (done.count(work.keys[i])) {
      ++stats.skipped;
    } else {
      pending.push_back(i);
    }
  }

  JsonlAppender out(options.out_file, options.write);
  ProgressReporter progress(pending.size(), options.progress, options.progress_interval_s);
  std::mutex out_mutex;
  std::string first_io_error;  // set once; no record is appended after it
  std::atomic<bool> stop{false};
  const auto start = Clock::now();
  const int threads = options.threads > 0 ? options.threads : omp_get_num_procs();
  const auto n = static_cast<std::ptrdiff_t>(pending.size());

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::ptrdiff_t j = 0; j < n; ++j) {
    if (stop.load()) continue;  // a write failed: start nothing new
    const std::size_t i = pending[static_cast<std::size_t>(j)];
    nlohmann::json record;
    bool failed = false;
    try {
      record = work.run(i);
    } catch (const std::exception& e) {
      record = work.error_record(i, e.what());
      failed = true;
    }
    record["key"] = work.keys[i];
    const bool ok = !failed && work.success && work.success(record);
    std::lock_guard<std::mutex> lock(out_mutex);
    if (!first_io_error.empty()) continue;  // finished after the failed write: not recorded
    try {
      out.append(record);
    } catch (const std::exception& e) {
      first_io_error = e.what();
      stop.store(true);
      continue;
    }
    ++stats.ran;
    if (failed) ++stats.errors;
    progress.tick(ok);
  }
  progress.finish();
  stats.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!first_io_error.empty())
    throw std::runtime_error("the run stopped at a failed write (" + std::to_string(stats.ran) + " of " +
                             std::to_string(pending.size()) + " episodes recorded): " + first_io_error +
                             "; fix the cause and finish the run with --resume");
  return stats;
}

}  // namespace rappids
