// Running suites end to end through the rappids-bench binary: thread-count
// independence, shards merged equal to the unsharded run, a run killed with
// SIGTERM and resumed equal to an uninterrupted one, bad suites running
// nothing, and the smoke suite's rappids-versus-paper comparison.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "metrics/record_lines.hpp"
#include "bench/harness/suite_run.hpp"
#include "bench/test/rappids_bench_process.hpp"


namespace rappids {
namespace {

namespace fs = std::filesystem;

using test_process::kBinary;
using test_process::run;
using test_process::spawn;
const std::string kSmoke = test_process::shipped_suite("smoke");

fs::path fresh_dir(const std::string& name) { return test_process::fresh_dir("suite_run", name); }

/// The run's records without timings, sorted by key: what must be identical.
std::vector<std::string> records(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& r : read_record_lines(dir / "episodes.jsonl")) out.push_back(deterministic_view(r).dump());
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t line_count(const fs::path& p) {
  std::ifstream in(p);
  return static_cast<std::size_t>(std::count(std::istreambuf_iterator<char>(in), {}, '\n'));
}

class SuiteRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = new fs::path(fresh_dir("reference"));
    ASSERT_EQ(run({"run", kSmoke, "--threads", "1", "--no-progress", "--out", reference_->string()}), 0);
  }
  static void TearDownTestSuite() { delete reference_; }
  static fs::path* reference_;
};
fs::path* SuiteRun::reference_ = nullptr;

TEST_F(SuiteRun, WritesEveryOutputAndTheSmokeComparison) {
  for (const char* f : {"run.json", "episodes.jsonl", "frames.csv.gz", "summary.json", "summary.csv", "tables.md",
                        "tables.tex"})
    EXPECT_TRUE(fs::exists(*reference_ / f)) << f;
  const auto recs = records(*reference_);
  EXPECT_EQ(recs.size(), 12u);  // 2 scene sets x 3 seeds x 2 variants
  std::ifstream in(*reference_ / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  int comparisons = 0;
  for (const auto& c : summary.at("comparisons")) {
    const std::set<std::string> pair{c.at("variant_a"), c.at("variant_b")};
    if (pair == std::set<std::string>{"paper", "rappids"}) {
      ++comparisons;
      EXPECT_EQ(c.at("n_pairs"), 3);
    }
  }
  EXPECT_EQ(comparisons, 2);  // one per scene set
  EXPECT_TRUE(summary.contains("provenance"));
}

TEST_F(SuiteRun, TwoThreadsGiveTheRecordsOfOne) {
  const fs::path d = fresh_dir("two_threads");
  ASSERT_EQ(run({"run", kSmoke, "--threads", "2", "--no-progress", "--out", d.string()}), 0);
  EXPECT_EQ(records(d), records(*reference_));
}

TEST_F(SuiteRun, ShardsMergeToTheUnshardedRun) {
  const fs::path s1 = fresh_dir("shard1"), s2 = fresh_dir("shard2"), merged = fresh_dir("merged");
  ASSERT_EQ(run({"run", kSmoke, "--shard", "1/2", "--no-progress", "--out", s1.string()}), 0);
  ASSERT_EQ(run({"run", kSmoke, "--shard", "2/2", "--no-progress", "--out", s2.string()}), 0);
  EXPECT_EQ(records(s1).size() + records(s2).size(), 12u);
  // An incomplete set of shards is refused.
  EXPECT_NE(run({"merge", fresh_dir("partial").string(), s1.string()}), 0);
  ASSERT_EQ(run({"merge", merged.string(), s1.string(), s2.string()}), 0);
  EXPECT_EQ(records(merged), records(*reference_));
}

TEST_F(SuiteRun, KilledRunResumesToTheUninterruptedResult) {
  const fs::path d = fresh_dir("killed");
  const pid_t pid = spawn({kBinary, "run", kSmoke, "--threads", "1", "--no-progress", "--out", d.string()});
  ASSERT_GT(pid, 0);
  const fs::path file = d / "episodes.jsonl";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (line_count(file) < 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  const std::size_t done = line_count(file);
  EXPECT_GE(done, 3u);
  EXPECT_LT(done, 12u);
  // Without --resume the directory is refused and nothing is lost.
  EXPECT_NE(run({"run", kSmoke, "--no-progress", "--out", d.string()}), 0);
  EXPECT_EQ(line_count(file), done);
  // A suite of another configuration under the same name is refused too.
  const fs::path other = fresh_dir("other_suite");
  fs::create_directories(other);
  std::ofstream(other / "smoke.yaml") << "suite: smoke\nseed: 91\nscene_sets: [{name: sparse, seeds: 1}]\nvariants: [paper]\n";
  EXPECT_NE(run({"run", (other / "smoke.yaml").string(), "--resume", "--no-progress", "--out", d.string()}), 0);
  EXPECT_EQ(line_count(file), done);
  // The same suite by another spelling of its path resumes: the path is not
  // part of the configuration.
  const std::string smoke_other_spelling = std::string(RAPPIDS_TEST_SOURCE_DIR) + "/bench/./suites/smoke.yaml";
  ASSERT_EQ(run({"run", smoke_other_spelling, "--resume", "--no-progress", "--out", d.string()}), 0);
  // run.json keeps the starting invocation's provenance and lists both
  // invocations (the refused ones are not among them).
  {
    std::ifstream in(d / "run.json");
    const nlohmann::json run_json = nlohmann::json::parse(in);
    const auto& inv = run_json.at("invocations");
    ASSERT_EQ(inv.size(), 2u);
    EXPECT_FALSE(inv[0].at("finished").get<bool>());
    EXPECT_TRUE(inv[1].at("finished").get<bool>());
    EXPECT_EQ(inv[1].at("episodes_resumed").get<std::size_t>(), done);
    EXPECT_EQ(inv[1].at("episodes_run").get<std::size_t>(), 12u - done);
    EXPECT_GT(inv[1].at("wall_s").get<double>(), 0.0);
    EXPECT_EQ(run_json.at("provenance"), inv[0].at("provenance"));
    EXPECT_NE(inv[1].at("provenance").at("command").get<std::string>().find("--resume"), std::string::npos);
    // The suite's path, given absolute (and with a "."), is recorded relative
    // to the source tree; the output directory outside it as typed.
    EXPECT_EQ(inv[1].at("provenance").at("command").get<std::string>(),
              "rappids-bench run bench/suites/smoke.yaml --resume --no-progress --out " + d.string());
  }
  const auto recs = records(d);
  std::set<std::string> keys;
  for (const auto& r : read_record_lines(file)) keys.insert(r.at("key").get<std::string>());
  EXPECT_EQ(keys.size(), recs.size()) << "an episode ran twice";
  EXPECT_EQ(recs, records(*reference_));
}

TEST_F(SuiteRun, ReportRebuildsTheSummaryFromTheRecords) {
  const fs::path d = fresh_dir("report");
  fs::create_directories(d);
  fs::copy_file(*reference_ / "run.json", d / "run.json");
  fs::copy_file(*reference_ / "episodes.jsonl", d / "episodes.jsonl");
  ASSERT_EQ(run({"report", d.string()}), 0);
  std::ifstream a(d / "tables.md"), b(*reference_ / "tables.md");
  std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
  // Identical apart from the provenance comment (report time).
  auto body = [](const std::string& t) { return t.substr(t.find("-->")); };
  EXPECT_EQ(body(ta), body(tb));
}

TEST(SuiteRunErrors, ABadSuiteRunsNothing) {
  const fs::path bad = fresh_dir("bad_suite_file");
  fs::create_directories(bad);
  std::ofstream(bad / "bad.yaml") << "suite: bad\nscene_sets: [{name: a, seeds: 1, density: -1}]\nvariants: [paper]\n";
  const fs::path out = fresh_dir("bad_out");
  EXPECT_NE(run({"run", (bad / "bad.yaml").string(), "--no-progress", "--out", out.string()}), 0);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(run({"run", kSmoke, "--shard", "3/2", "--out", out.string()}), 0);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace rappids
