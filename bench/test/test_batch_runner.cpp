// The batch runner: records appended whole, resume without running any job
// twice, shards that partition the jobs, errors recorded, thread-count
// independence.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "bench/harness/batch_runner.hpp"
#include "bench/harness/jsonl_file.hpp"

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
  for (const auto& r : read_jsonl(p)) lines.push_back(r.dump());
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
  EXPECT_EQ(read_jsonl(p).size(), 3u);  // nothing lost
}

TEST(BatchRunner, ResumeRunsOnlyTheMissingJobsAndRepairsATornLine) {
  const auto full = temp_file("full.jsonl"), part = temp_file("part.jsonl");
  BatchOptions o;
  o.progress = false;
  o.out_file = full;
  run_batch(make_work(20, nullptr), o);
  // Simulate a run killed after 7 records, the 8th half-written.
  {
    auto records = read_jsonl(full);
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
  for (const auto& r : read_jsonl(p)) {
    if (r.at("end") == "error") {
      ++errors;
      EXPECT_EQ(r.at("key"), "job4");
      EXPECT_EQ(r.at("message"), "boom 4");
    }
  }
  EXPECT_EQ(errors, 1);
}

TEST(BatchRunner, RejectsDuplicateKeys) {
  BatchWork w = make_work(3, nullptr);
  w.keys[2] = w.keys[0];
  BatchOptions o;
  o.progress = false;
  o.out_file = temp_file("dup.jsonl");
  EXPECT_THROW(run_batch(w, o), std::invalid_argument);
}

}  // namespace
}  // namespace rappids
