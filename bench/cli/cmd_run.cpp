// `rappids-bench run SUITE`, `merge OUT SHARD...`, `report DIR`: the suite
// runner, the shard merger and the report rebuilder (bench/harness/suite_run.hpp).
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_run.hpp"

namespace rappids::cli {
namespace {

struct RunCliOptions {
  std::string suite;
  int threads = 0;
  std::optional<std::string> out;  ///< unset: out/<suite name>
  bool resume = false;
  std::string shard = "1/1";
  bool no_progress = false;
  bool allow_different_build = false;
};

/// The most threads `run --threads` accepts (OpenMP itself crashes far beyond).
constexpr int kMaxThreads = 1024;

/// Episodes that threw are not results: the command fails, after writing
/// everything, so scripts notice (resume runs them again).
void fail_on_errors(std::size_t errors, const std::string& what) {
  if (errors > 0)
    throw std::runtime_error(std::to_string(errors) + " episode" + (errors == 1 ? "" : "s") +
                             " ended in error (an exception; see end_message in episodes.jsonl): " + what);
}

void run_run(const RunCliOptions& o, const std::string& command_line) {
  // Validate the whole suite (and the options) before anything runs.
  const StrategyRegistry registry = make_builtin_strategy_registry();
  const Suite suite = load_suite(o.suite, registry);
  RunOptions options;
  options.shard = ShardSpec::parse(o.shard);
  if (o.threads < 0 || o.threads > kMaxThreads)
    throw std::invalid_argument("--threads must be in 0.." + std::to_string(kMaxThreads) + " (0 = all cores), got " +
                                std::to_string(o.threads));
  options.threads = o.threads;
  options.out_dir = o.out ? std::filesystem::path(*o.out) : std::filesystem::path("out") / suite.name;
  options.resume = o.resume;
  options.progress = !o.no_progress;
  options.command_line = command_line;
  options.allow_different_build = o.allow_different_build;
  const BatchStats s = run_suite(suite, registry, options);
  std::cout << "run: " << suite.name << " shard " << options.shard.to_string() << ": " << s.ran << " episodes run, "
            << s.skipped << " resumed, " << s.errors << " errors in " << s.wall_s << " s ("
            << (s.wall_s > 0 ? 60.0 * static_cast<double>(s.ran) / s.wall_s : 0.0) << " episodes/min) -> "
            << options.out_dir.string() << "\n";
  fail_on_errors(s.errors, "they are left out of the rates; fix the cause and run again with --resume to retry them");
}


}  // namespace

void add_run_commands(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<RunCliOptions>();
  auto* run = app.add_subcommand("run", "run a suite of planner variants over scene sets (episodes in parallel)");
  run->add_option("suite", o->suite, "suite file (YAML), e.g. bench/suites/smoke.yaml")->required();
  run->add_option("--threads", o->threads, "episodes in parallel; 0 = all cores")->capture_default_str();
  run->add_option("--out", o->out, "output directory (default out/<suite name>)")->check(kNotEmpty);
  run->add_flag("--resume", o->resume, "finish an interrupted run in --out without running any episode twice");
  run->add_option("--shard", o->shard, "run the K-th of N deterministic shares of the episodes")->capture_default_str();
  run->add_flag("--no-progress", o->no_progress, "no progress output on stderr");
  run->add_flag("--allow-different-build", o->allow_different_build,
                "with --resume: finish a run started by a different commit or build (refused otherwise)");
  run->callback([o, &command_line] { run_run(*o, command_line); });

  auto out_dir = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  auto* merge = app.add_subcommand("merge", "merge the shard directories of one suite into one result");
  merge->add_option("out", *out_dir, "output directory (new or empty)")->required()->check(kNotEmpty);
  merge->add_option("shards", *shards, "shard directories written by run --shard K/N")->required();
  merge->callback([out_dir, shards, &command_line] {
    std::vector<std::filesystem::path> dirs(shards->begin(), shards->end());
    const std::size_t errors = merge_runs(*out_dir, dirs, command_line);
    std::cout << "merge: " << dirs.size() << " shards -> " << *out_dir << "\n";
    fail_on_errors(errors, "merged, but left out of the rates; --resume their shards to retry them, then merge again");
  });

  auto report_dir = std::make_shared<std::string>();
  auto* report = app.add_subcommand("report", "rebuild a run directory's summary and tables from its records");
  report->add_option("dir", *report_dir, "run directory")->required()->check(CLI::ExistingDirectory);
  report->callback([report_dir] {
    write_run_reports(*report_dir);
    std::cout << "report: rebuilt summary.json, summary.csv, tables.md, tables.tex, frames.csv.gz in " << *report_dir
              << "\n";
  });
}

}  // namespace rappids::cli
