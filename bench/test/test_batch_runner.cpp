// The batch runner: records appended whole, resume without running any job
// twice, shards that partition the jobs, errors recorded, thread-count
// independence.
#include <gtest/gtest.h>

#include <algorithm>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <memory>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>
#include <set>
#include <stdexcept>

#include "bench/harness/batch_runner.hpp"
#include "bench/harness/jsonl_file.hpp"
#include "metrics/record_lines.hpp"

namespace rappids {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("rappids_batch_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto p = dir / name;
  std::filesystem::remove(p);
  return p;
}

BatchWork make_work(std::size_t n, std::atomic<int>* calls, std::size_t throw_at = SIZE_MAX) {
  BatchWork w;
  for (std::size_t i = 0; i < n; ++i) w.keys.push_back("job" + std::to_string(i));
  w.run = [calls, throw_at](std::size_t i) {
    if (calls) ++*calls;
    if (i == throw_at) throw std::runtime_error("boom " + std::to_string(i));
    // A deterministic function of i only.
    double x = 0;
    for (std::size_t k = 0; k < 1000 * (i % 7 + 1); ++k) x += 1.0 / static_cast<double>(k + i + 1);
    return nlohmann::json{{"end", i % 3 == 0 ? "collision" : "reached"}, {"value", x}};
  };
  w.error_record = [](std::size_t, const std::string& msg) { return nlohmann::json{{"end", "error"}, {"message", msg}}; };
  w.success = [](const nlohmann::json& r) { return r.at("end") == "reached"; };
  return w;
}

std::vector<std::string> sorted_lines(const std::filesystem::path& p) {
  std::vector<std::string> lines;
  for (const auto& r : read_record_lines(p)) lines.push_back(r.dump());
  std::sort(lines.begin(), lines.end());
  return lines;
}

TEST(ShardSpec, ParsesAndRejects) {
  const ShardSpec s = ShardSpec::parse("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  EXPECT_TRUE(s.contains(1));
  EXPECT_FALSE(s.contains(2));
  for (const char* bad : {"", "3", "0/2", "3/2", "a/b", "1/", "/2", "1/2x", "-1/2"}) {
    EXPECT_THROW(ShardSpec::parse(bad), std::invalid_argument) << bad;
  }
}

TEST(ShardSpec, MessagesGiveFieldRequirementAndValue) {
  auto message = [](const std::string& text) {
    try {
      (void)ShardSpec::parse(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message("3/2"), "ShardSpec.index must be in [1, 2], got 3");
  EXPECT_EQ(message("1/0"), "ShardSpec.count must be >= 1, got 0");
  EXPECT_EQ(message("1/x"), "--shard expects K/N (e.g. 1/4), got '1/x'");
}

TEST(BatchRunner, OneAndTwoThreadsGiveTheSameRecords) {
  const auto a = temp_file("t1.jsonl"), b = temp_file("t2.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = a;
  o.threads = 1;
  run_batch(make_work(40, nullptr), o);
  o.out_file = b;
  o.threads = 2;
  run_batch(make_work(40, nullptr), o);
  const auto la = sorted_lines(a);
  EXPECT_EQ(la.size(), 40u);
  EXPECT_EQ(la, sorted_lines(b));
}

TEST(BatchRunner, RefusesToOverwriteWithoutResume) {
  const auto p = temp_file("exists.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = p;
  run_batch(make_work(3, nullptr), o);
  EXPECT_THROW(run_batch(make_work(3, nullptr), o), std::runtime_error);
  EXPECT_EQ(read_record_lines(p).size(), 3u);  // nothing lost
}

TEST(BatchRunner, ResumeRunsOnlyTheMissingJobsAndRepairsATornLine) {
  const auto full = temp_file("full.jsonl"), part = temp_file("part.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = full;
  run_batch(make_work(20, nullptr), o);
  // Simulate a run killed after 7 records, the 8th half-written.
  {
    auto records = read_record_lines(full);
    std::ofstream out(part, std::ios::binary);
    for (int i = 0; i < 7; ++i) out << records[static_cast<std::size_t>(i)].dump() << '\n';
    out << records[7].dump().substr(0, 10);  // torn
  }
  std::atomic<int> calls{0};
  o.out_file = part;
  o.resume = true;
  const BatchStats s = run_batch(make_work(20, &calls), o);
  EXPECT_EQ(s.skipped, 7u);
  EXPECT_EQ(s.ran, 13u);
  EXPECT_EQ(calls.load(), 13);
  const auto lines = sorted_lines(part);
  std::set<std::string> unique(lines.begin(), lines.end());
  EXPECT_EQ(unique.size(), lines.size()) << "a job ran twice";
  EXPECT_EQ(lines, sorted_lines(full));
  // A second resume has nothing left to do.
  calls = 0;
  EXPECT_EQ(run_batch(make_work(20, &calls), o).ran, 0u);
  EXPECT_EQ(calls.load(), 0);
}

TEST(BatchRunner, ResumeRejectsAFileOfAnotherRun) {
  const auto p = temp_file("other.jsonl");
  {
    std::ofstream out(p);
    out << R"({"key":"not-a-job"})" << '\n';
  }
  BatchOptions o;
  o.progress = false;
  o.out_file = p;
  o.resume = true;
  EXPECT_THROW(run_batch(make_work(3, nullptr), o), std::runtime_error);
}

TEST(BatchRunner, ShardsPartitionTheJobsAndMergeToTheFullRun) {
  const auto full = temp_file("sfull.jsonl"), s1 = temp_file("s1.jsonl"), s2 = temp_file("s2.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = full;
  run_batch(make_work(25, nullptr), o);
  o.shard = ShardSpec::parse("1/2");
  o.out_file = s1;
  EXPECT_EQ(run_batch(make_work(25, nullptr), o).ran, 13u);
  o.shard = ShardSpec::parse("2/2");
  o.out_file = s2;
  EXPECT_EQ(run_batch(make_work(25, nullptr), o).ran, 12u);
  auto merged = sorted_lines(s1);
  const auto second = sorted_lines(s2);
  merged.insert(merged.end(), second.begin(), second.end());
  std::sort(merged.begin(), merged.end());
  EXPECT_EQ(merged, sorted_lines(full));
}

TEST(BatchRunner, AThrowingJobIsRecordedAsErrorAndTheRunGoesOn) {
  const auto p = temp_file("err.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = p;
  const BatchStats s = run_batch(make_work(10, nullptr, 4), o);
  EXPECT_EQ(s.ran, 10u);
  EXPECT_EQ(s.errors, 1u);
  int errors = 0;
  for (const auto& r : read_record_lines(p)) {
    if (r.at("end") == "error") {
      ++errors;
      EXPECT_EQ(r.at("key"), "job4");
      EXPECT_EQ(r.at("message"), "boom 4");
    }
  }
  EXPECT_EQ(errors, 1);
}

/// A writer whose `fail_at`-th call (1-based) fails once, as a full disk
/// that is freed again would: with `short_first`, that call writes half of
/// its bytes and the next call fails with ENOSPC instead.
struct TransientFault {
  int fail_at = 0;
  bool short_first = false;
  std::shared_ptr<std::atomic<int>> calls = std::make_shared<std::atomic<int>>(0);
  ssize_t operator()(int fd, const void* data, std::size_t size) const {
    const int call = ++*calls;
    if (short_first && call == fail_at && size > 1) return ::write(fd, data, size / 2);
    if (call == (short_first ? fail_at + 1 : fail_at)) {
      errno = ENOSPC;
      return -1;
    }
    return ::write(fd, data, size);
  }
};

/// True if the file is empty or every line is a whole JSON record.
bool ends_in_whole_records(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  if (text.empty()) return true;
  if (text.back() != '\n') return false;
  try {
    read_record_lines(p);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

// Issue 11 defect 1: a failed append used to leave a partial record glued
// to the next one, and the run went on; resume then failed for good.
TEST(BatchRunner, AFailedWriteStopsTheRunAndResumeGivesTheUninterruptedRecords) {
  constexpr std::size_t kJobs = 12;
  const auto reference = temp_file("fault_ref.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = reference;
  run_batch(make_work(kJobs, nullptr), o);
  const auto expected = sorted_lines(reference);
  ASSERT_EQ(expected.size(), kJobs);
  for (const int threads : {1, 2}) {
    for (const bool short_first : {false, true}) {
      for (int k = 1; k <= static_cast<int>(kJobs); ++k) {
        SCOPED_TRACE("threads " + std::to_string(threads) + ", write " + std::to_string(k) +
                     (short_first ? " short" : " fails"));
        const auto p = temp_file("fault.jsonl");
        std::atomic<int> calls{0};
        TransientFault fault{k, short_first};
        BatchOptions f = o;
        f.out_file = p;
        f.threads = threads;
        f.write = fault;
        EXPECT_THROW(run_batch(make_work(kJobs, &calls), f), std::runtime_error);
        EXPECT_TRUE(ends_in_whole_records(p));
        EXPECT_EQ(read_record_lines(p).size(), static_cast<std::size_t>(k - 1));
        // Stopped at the failed write: with one thread the k-th job was the last to run.
        if (threads == 1) EXPECT_EQ(calls.load(), k);
        else EXPECT_LE(calls.load(), k + threads);
        BatchOptions r = o;
        r.out_file = p;
        r.threads = threads;
        r.resume = true;
        const BatchStats s = run_batch(make_work(kJobs, nullptr), r);
        EXPECT_EQ(s.skipped, static_cast<std::size_t>(k - 1));
        EXPECT_EQ(sorted_lines(p), expected);
      }
    }
  }
}

// The atomic writers (run.json, the sorted records, reports) leave the old
// file intact and no temporary file when a write fails.
TEST(BatchRunner, AFailedAtomicWriteKeepsTheOldFileAndLeavesNoTemporary) {
  const auto p = temp_file("atomic.jsonl");
  write_jsonl_atomic(p, {nlohmann::json{{"key", "old"}}});
  EXPECT_THROW(write_jsonl_atomic(p, {nlohmann::json{{"key", "new"}}}, TransientFault{1, true}), std::runtime_error);
  ASSERT_EQ(read_record_lines(p).size(), 1u);
  EXPECT_EQ(read_record_lines(p)[0].at("key"), "old");
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

// Issue 11 defect 10: a process killed while writing a file atomically left
// its *.tmp file behind until the next run. The child dies (SIGKILL, as a
// kill -9 would) in the middle of writing.
TEST(BatchRunner, AKillInsideAnAtomicWriteLeavesNoTemporaryFile) {
  const auto dir = temp_file("killdir");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const WriteFunction die_midway = [](int fd, const void* data, std::size_t size) -> ssize_t {
      (void)!::write(fd, data, size / 2);
      ::kill(::getpid(), SIGKILL);
      return -1;
    };
    try {
      write_jsonl_atomic(dir / "episodes.jsonl", {nlohmann::json{{"key", std::string(10000, 'x')}}}, die_midway);
    } catch (...) {
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a temporary file was left behind";
}

// Issue 11 defect 5: error records are retried on resume (once, not
// duplicated) and replaced by the job's real record.
TEST(BatchRunner, ResumeRunsErrorRecordsAgain) {
  const auto p = temp_file("retry.jsonl"), reference = temp_file("retry_ref.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = reference;
  run_batch(make_work(10, nullptr), o);
  o.out_file = p;
  BatchWork failing = make_work(10, nullptr, 4);
  failing.is_error = [](const nlohmann::json& r) { return r.at("end") == "error"; };
  EXPECT_EQ(run_batch(failing, o).errors, 1u);
  o.resume = true;
  std::atomic<int> calls{0};
  BatchWork fixed = make_work(10, &calls);
  fixed.is_error = failing.is_error;
  const BatchStats s = run_batch(fixed, o);
  EXPECT_EQ(s.retried, 1u);
  EXPECT_EQ(s.ran, 1u);
  EXPECT_EQ(calls.load(), 1);
  EXPECT_EQ(sorted_lines(p), sorted_lines(reference));
}

TEST(BatchRunner, RejectsDuplicateKeys) {
  BatchWork w = make_work(3, nullptr);
  w.keys[2] = w.keys[0];
  BatchOptions o;
  o.progress = false;
  o.out_file = temp_file("dup.jsonl");
  EXPECT_THROW(run_batch(w, o), std::invalid_argument);
}

TEST(JsonlFile, TheCanonicalSortCopiesEachRecordsBytesInKeyOrder) {
  // Against the old way (parse every record, sort, re-dump): the same bytes.
  std::vector<nlohmann::json> records;
  for (int i = 0; i < 40; ++i) {
    std::string key = "k";
    key += std::to_string((i * 17) % 40);  // (not "k" + ...: GCC 12's false -Wrestrict)
    nlohmann::json r = {{"key", key}, {"x", 0.1 * i}, {"frames", nlohmann::json::array()}};
    for (int f = 0; f < i % 5; ++f) r["frames"].push_back({{"t_s", f / 30.0}, {"s", "a\"b"}});
    records.push_back(r);
  }
  const auto p = temp_file("sort.jsonl");
  write_jsonl_atomic(p, records);
  {
    std::ofstream torn(p, std::ios::app);
    torn << "{\"key\":\"k99\"";  // a torn last line: dropped, as the reader drops it
  }
  sort_jsonl_by_key(p);
  std::vector<nlohmann::json> sorted = records;
  std::sort(sorted.begin(), sorted.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a.at("key").get<std::string>() < b.at("key").get<std::string>();
  });
  const auto expected = temp_file("sort_expected.jsonl");
  write_jsonl_atomic(expected, sorted);
  std::ifstream a(p), b(expected);
  const std::string got((std::istreambuf_iterator<char>(a)), {}), want((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(got, want);
  EXPECT_EQ(read_record_lines(p), sorted);
}

TEST(JsonlFile, TheCanonicalSortRefusesARecordWithoutAKeyOrAKeyTwiceAndLeavesTheFile) {
  const auto p = temp_file("sort_bad.jsonl");
  for (const auto& [text, message] :
       std::vector<std::pair<std::string, std::string>>{{"{\"key\":\"b\"}\n{\"x\":1}\n", ":2: a record without a key"},
                                                        {"{\"key\":\"b\"}\n{\"key\":\"a\"}\n{\"key\":\"b\"}\n",
                                                         ":3: key 'b' again (first at line 1)"}}) {
    std::ofstream(p, std::ios::trunc) << text;
    try {
      sort_jsonl_by_key(p);
      ADD_FAILURE() << "no error for " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), p.string() + message);
    }
    std::ifstream in(p);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), text);
  }
}

}  // namespace
}  // namespace rappids
