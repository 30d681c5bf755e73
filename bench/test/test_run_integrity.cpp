// Run-directory integrity through the rappids-bench binary (issue 11): the
// directory lock against a second process, merge refusing an existing
// output and checking keys before writing, resume refusing a different
// build or records without run.json, error episodes retried on resume and
// failing the command, and option bounds that used to pass.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "metrics/record_lines.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_run.hpp"
#include "bench/test/rappids_bench_process.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;
using test_process::Captured;
using test_process::kBinary;

fs::path fresh_dir(const std::string& name) { return test_process::fresh_dir("integrity", name); }

Captured run(const std::vector<std::string>& args, const std::string& log) {
  return test_process::run_captured(args, fresh_dir("log_" + log));
}

/// tiny.yaml: one short scene set, 2 seeds x 2 variants, no frames.
std::string write_suite(const std::string& name) {
  const fs::path dir = fresh_dir("suite_" + name);
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "suite: " << name << "\nseed: 3\n"
                   << "scene_sets: [{name: sparse, family: sparse, spec: {length: 20}, seeds: 2}]\n"
                   << "variants: [rappids, paper]\n"
                   << "episode: {time_limit_s: 20, goal_distance: 15, record_frames: false,\n"
                   << "          camera: {width: 160, height: 120, fx: 96.5, fy: 96.5, cx: 80, cy: 60}}\n"
                   << "planner: {candidates: 200}\n";
  return p.string();
}

std::vector<nlohmann::json> records_of(const fs::path& dir) { return read_record_lines(dir / "episodes.jsonl"); }

std::vector<std::string> deterministic(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& r : records_of(dir)) out.push_back(deterministic_view(r).dump());
  std::sort(out.begin(), out.end());
  return out;
}

void write_records(const fs::path& dir, const std::vector<nlohmann::json>& records) {
  std::ofstream out(dir / "episodes.jsonl", std::ios::trunc);
  for (const auto& r : records) out << r.dump() << '\n';
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

class RunIntegrity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tiny_ = new std::string(write_suite("tiny"));
    reference_ = new fs::path(fresh_dir("reference"));
    const Captured r = run({"run", *tiny_, "--threads", "1", "--no-progress", "--out", reference_->string()}, "ref");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete tiny_;
    delete reference_;
  }
  static std::string* tiny_;
  static fs::path* reference_;
};
std::string* RunIntegrity::tiny_ = nullptr;
fs::path* RunIntegrity::reference_ = nullptr;

// Defect 2: a second process on the same run directory (a resume, or a
// second fresh run) used to write into it too: 18 records for 12 keys.
TEST_F(RunIntegrity, TwoProcessesNeverWriteOneRunDirectory) {
  const fs::path d = fresh_dir("locked");
  const std::string smoke = test_process::shipped_suite("smoke");
  const pid_t first =
      test_process::spawn({kBinary, "run", smoke, "--threads", "1", "--no-progress", "--out", d.string()});
  ASSERT_GT(first, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(d / "run.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(fs::exists(d / "run.json"));
  const Captured resume = run({"run", smoke, "--threads", "1", "--no-progress", "--out", d.string(), "--resume"}, "l1");
  const Captured fresh = run({"run", smoke, "--threads", "1", "--no-progress", "--out", d.string()}, "l2");
  int status = 0;
  const bool first_still_running = ::waitpid(first, &status, WNOHANG) == 0;
  const int first_code = first_still_running ? test_process::wait_exit_code(first)
                                             : (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
  EXPECT_EQ(first_code, 0);
  if (first_still_running) {
    EXPECT_NE(resume.code, 0);
    EXPECT_NE(resume.err.find("in use by another rappids-bench process (pid " + std::to_string(first) + ")"),
              std::string::npos)
        << resume.err;
    EXPECT_NE(fresh.code, 0);
    EXPECT_NE(fresh.err.find("in use by another"), std::string::npos) << fresh.err;
  }
  const auto recs = records_of(d);
  std::set<std::string> keys;
  for (const auto& r : recs) keys.insert(r.at("key").get<std::string>());
  EXPECT_EQ(recs.size(), 12u);
  EXPECT_EQ(keys.size(), 12u);
  // The lock died with its process: a later resume works (nothing to do).
  const Captured again = run({"run", smoke, "--no-progress", "--out", d.string(), "--resume"}, "l3");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(records_of(d).size(), 12u);
}

// A killed holder (SIGKILL) releases the lock at once.
TEST_F(RunIntegrity, AKilledRunLeavesNoStaleLock) {
  const fs::path d = fresh_dir("killed");
  const pid_t pid = test_process::spawn(
      {kBinary, "run", test_process::shipped_suite("smoke"), "--threads", "1", "--no-progress", "--out", d.string()});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(d / "run.json") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  test_process::wait_exit_code(pid);
  const Captured r = run({"run", test_process::shipped_suite("smoke"), "--threads", "2", "--no-progress", "--out",
                          d.string(), "--resume"},
                         "k1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(records_of(d).size(), 12u);
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

// Defect 3: merge silently replaced the records of an existing run directory.
TEST_F(RunIntegrity, MergeRefusesAnExistingOutputDirectory) {
  const fs::path s1 = fresh_dir("m_s1"), s2 = fresh_dir("m_s2"), victim = fresh_dir("m_victim");
  ASSERT_EQ(run({"run", *tiny_, "--shard", "1/2", "--no-progress", "--out", s1.string()}, "m1").code, 0);
  ASSERT_EQ(run({"run", *tiny_, "--shard", "2/2", "--no-progress", "--out", s2.string()}, "m2").code, 0);
  ASSERT_EQ(run({"run", write_suite("other"), "--no-progress", "--out", victim.string()}, "m3").code, 0);
  const auto before = deterministic(victim);
  const Captured r = run({"merge", victim.string(), s1.string(), s2.string()}, "m4");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("not empty"), std::string::npos) << r.err;
  EXPECT_EQ(deterministic(victim), before);
  EXPECT_EQ(read_json(victim / "run.json").at("suite").at("suite"), "other");
  // Into a new directory the merge equals the unsharded run.
  const fs::path merged = fresh_dir("m_merged");
  const Captured ok = run({"merge", merged.string(), s1.string(), s2.string()}, "m5");
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(deterministic(merged), deterministic(*reference_));
  EXPECT_NE(run({"merge", "", s1.string(), s2.string()}, "m6").code, 0);
}

// Defect 4: merge counted records instead of checking their keys, and found
// invalid records only after writing (half a directory left behind), with
// messages that named no file.
TEST_F(RunIntegrity, MergeChecksEveryKeyAndRecordBeforeWriting) {
  const fs::path s1 = fresh_dir("k_s1"), s2 = fresh_dir("k_s2");
  ASSERT_EQ(run({"run", *tiny_, "--shard", "1/2", "--no-progress", "--out", s1.string()}, "k1").code, 0);
  ASSERT_EQ(run({"run", *tiny_, "--shard", "2/2", "--no-progress", "--out", s2.string()}, "k2").code, 0);
  const auto good = records_of(s1);
  struct Case {
    std::string name, expect;
    std::function<void(std::vector<nlohmann::json>&)> mutate;
  };
  const std::vector<Case> cases = {
      {"foreign key", "zzz/s9/e0/paper", [](auto& r) { r[0]["key"] = "zzz/s9/e0/paper"; }},
      {"another shard's key", "another shard", [&](auto& r) { r[0]["key"] = records_of(s2)[0]["key"]; }},
      {"no key", "no \"key\"", [](auto& r) { r[0].erase("key"); }},
      {"invalid record", "not a valid episode record", [](auto& r) { r[0].erase("suite"); }},
      {"missing record", "missing", [](auto& r) { r.pop_back(); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path bad = fresh_dir("k_bad");
    fs::create_directories(bad);
    fs::copy_file(s1 / "run.json", bad / "run.json");
    auto recs = good;
    c.mutate(recs);
    write_records(bad, recs);
    const fs::path out = fresh_dir("k_out");
    const Captured r = run({"merge", out.string(), bad.string(), s2.string()}, "k3");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    if (c.name != "missing record") {
      EXPECT_NE(r.err.find((bad / "episodes.jsonl").string()), std::string::npos) << "names the file: " << r.err;
    }
    EXPECT_FALSE(fs::exists(out)) << "nothing is written";
  }
  // A run.json without its suite names the file too.
  const fs::path bad = fresh_dir("k_badrun");
  fs::create_directories(bad);
  nlohmann::json run_json = read_json(s1 / "run.json");
  run_json.erase("suite");
  std::ofstream(bad / "run.json") << run_json.dump();
  write_records(bad, good);
  const Captured r = run({"merge", fresh_dir("k_out2").string(), bad.string(), s2.string()}, "k4");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find((bad / "run.json").string()), std::string::npos) << r.err;
}

/// A copy of the reference run without its last record (so a resume has work).
fs::path unfinished_copy(const fs::path& reference, const std::string& name) {
  const fs::path d = fresh_dir(name);
  fs::create_directories(d);
  fs::copy_file(reference / "run.json", d / "run.json");
  auto recs = records_of(reference);
  recs.pop_back();
  write_records(d, recs);
  return d;
}

// Defect 6: a resume by a binary of another commit or build mixed its
// records with the old ones silently.
TEST_F(RunIntegrity, ResumeRefusesADifferentBuildUnlessAllowed) {
  const fs::path d = unfinished_copy(*reference_, "build");
  nlohmann::json run_json = read_json(d / "run.json");
  run_json["provenance"]["git_commit"] = "0123456789abcdef";
  std::ofstream(d / "run.json", std::ios::trunc) << run_json.dump(2);
  const Captured refused = run({"run", *tiny_, "--no-progress", "--out", d.string(), "--resume"}, "b1");
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.err.find("different build"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("0123456789abcdef"), std::string::npos) << refused.err;
  EXPECT_EQ(records_of(d).size(), 3u);
  const Captured allowed =
      run({"run", *tiny_, "--no-progress", "--out", d.string(), "--resume", "--allow-different-build"}, "b2");
  EXPECT_EQ(allowed.code, 0) << allowed.err;
  EXPECT_NE(allowed.err.find("warning"), std::string::npos) << allowed.err;
  EXPECT_EQ(deterministic(d), deterministic(*reference_));
  EXPECT_TRUE(read_json(d / "run.json").at("invocations").back().value("allow_different_build", false));
}

// Defect 6: records without run.json were resumed under whatever suite was given.
TEST_F(RunIntegrity, RecordsWithoutRunJsonAreRefused) {
  const fs::path d = unfinished_copy(*reference_, "norunjson");
  fs::remove(d / "run.json");
  for (const bool resume : {true, false}) {
    std::vector<std::string> args{"run", *tiny_, "--no-progress", "--out", d.string()};
    if (resume) args.push_back("--resume");
    const Captured r = run(args, "n1");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("no run.json"), std::string::npos) << r.err;
  }
  EXPECT_EQ(records_of(d).size(), 3u);
  EXPECT_FALSE(fs::exists(d / "run.json"));
}

// Defect 5: error episodes were never retried on resume, and a merge (or
// run) holding them exited 0 with tables that did not show them.
TEST_F(RunIntegrity, ErrorEpisodesAreRetriedShownAndFailTheCommand) {
  const fs::path d = fresh_dir("errors");
  fs::create_directories(d);
  fs::copy_file(reference_->string() + "/run.json", d / "run.json");
  auto recs = records_of(*reference_);
  nlohmann::json& victim = recs[1];
  const std::string key = victim.at("key");
  victim["end"] = "error";
  victim["cause"] = "error";
  victim["collision"] = nullptr;
  victim["timeout"] = nullptr;
  victim["end_message"] = "std::bad_alloc";
  write_records(d, recs);
  // merge of a directory holding an error: written, shown, and exit != 0.
  const fs::path merged = fresh_dir("errors_merged");
  const Captured m = run({"merge", merged.string(), d.string()}, "e1");
  EXPECT_NE(m.code, 0);
  EXPECT_NE(m.err.find("1 episode ended in error"), std::string::npos) << m.err;
  const std::string tables = test_process::read_text(merged / "tables.md");
  EXPECT_NE(tables.find("errors (not in rates)"), std::string::npos) << tables;
  const nlohmann::json summary = read_json(merged / "summary.json");
  std::uint64_t errors = 0;
  for (const auto& g : summary.at("groups")) errors += g.at("ends").at("error").get<std::uint64_t>();
  EXPECT_EQ(errors, 1u);
  // resume runs the error episode again and replaces its record.
  const Captured r = run({"run", *tiny_, "--no-progress", "--out", d.string(), "--resume"}, "e2");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(deterministic(d), deterministic(*reference_));
  EXPECT_EQ(read_json(d / "run.json").at("invocations").back().at("errors_retried"), 1);
}

// Defect 7 (run --threads) and 10 (--out ""): refused with a message.
TEST_F(RunIntegrity, OptionBoundsAreRefused) {
  const fs::path d = fresh_dir("bounds");
  const Captured threads = run({"run", *tiny_, "--threads", "100000", "--out", d.string()}, "o1");
  EXPECT_NE(threads.code, 0);
  EXPECT_NE(threads.err.find("--threads must be in 0..1024"), std::string::npos) << threads.err;
  const Captured empty = run({"run", *tiny_, "--out", ""}, "o2");
  EXPECT_NE(empty.code, 0);
  EXPECT_NE(empty.err.find("--out"), std::string::npos) << empty.err;
  EXPECT_FALSE(fs::exists(d));
}

// Defect 10: a --compare directory of garbage was reported as "holds no
// record of episode ...", as if the run were unfinished.
TEST_F(RunIntegrity, ReplayNamesAGarbageCompareFile) {
  const fs::path d = fresh_dir("garbage");
  fs::create_directories(d);
  fs::copy_file(*reference_ / "run.json", d / "run.json");
  std::ofstream(d / "episodes.jsonl") << "this is not a record\n";
  const Captured r = run({"replay", *tiny_, "--sample", "1", "--compare", d.string(), "--out",
                          fresh_dir("garbage_out").string()},
                         "g1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find((d / "episodes.jsonl").string() + ":1: not an episode record"), std::string::npos) << r.err;
}

// Defects 7 and 10 on the other commands: bounds with a message, no wrap.
TEST(CliBounds, FlyAndCheckRefuseWhatTheyCannotDo) {
  const fs::path out = fresh_dir("fly_out");
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  for (const Case& c : std::vector<Case>{
           {{"fly", "--episode-seed", "-1"}, "--episode-seed"},
           {{"fly", "--candidates", "2000000000"}, "PlannerBudget.max_candidates must be in [1, 1000000], or -1 (off)"},
           {{"fly", "--time-limit", "1e7"}, "EpisodeSettings.time_limit_s must be in (0, 3600], got 1e+07"},
           {{"fly", "--out", ""}, "--out"},
           {{"check", "--scenes-count", "0"}, "--scenes-count"},
           {{"scene", "--density", "1000"}, "density"},
       }) {
    std::vector<std::string> args = c.args;
    if (std::find(args.begin(), args.end(), "--out") == args.end()) {
      args.push_back("--out");
      args.push_back(out.string());
    }
    const Captured r = run(args, "cli");
    EXPECT_NE(r.code, 0) << args[1];
    EXPECT_LT(r.code, 128) << args[1] << ": a crash";
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_LT(r.err.size(), 400u) << "a short message: " << r.err;  // not a 309-digit bound
  }
  EXPECT_FALSE(fs::exists(out / "episode.json"));
}

// The episode keys merge expects are the suite's own.
TEST(SuiteEpisodeKeys, MatchTheSuitesEpisodes) {
  for (const char* name : {"smoke", "nightly", "paper"}) {
    const Suite s = load_suite(test_process::shipped_suite(name));
    std::vector<std::string> keys;
    for (const auto& e : s.episodes()) keys.push_back(e.key);
    EXPECT_EQ(suite_episode_keys(s.to_json()), keys) << name;
  }
}

}  // namespace
}  // namespace rappids
