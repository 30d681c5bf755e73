// The report's difficulty join on the committed results/difficulty run: its
// Spearman rho of view_best_depth with the paper planner's per-scene success
// equals scipy's (scripts/difficulty_report.py -> correlation.json), and the
// terciles split its 48 scenes 16 / 16 / 16 with every episode counted once.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/replay.hpp"
#include "bench/harness/suite_run.hpp"
#include "metrics/difficulty_summary.hpp"
#include "metrics/records.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;
const fs::path kRun = fs::path(RAPPIDS_TEST_SOURCE_DIR) / "results/difficulty";

TEST(DifficultyTables, SpearmanEqualsScipysOnTheCommittedDifficultyRun) {
  if (!fs::exists(kRun / "run.json")) GTEST_SKIP() << "results/difficulty is not committed";
  const nlohmann::json run = read_run_json(kRun);
  const std::vector<std::string> keys = suite_episode_keys(run.at("suite"));
  const auto by_key = read_run_records(kRun, std::set<std::string>(keys.begin(), keys.end()));
  ASSERT_EQ(by_key.size(), keys.size());
  std::vector<EpisodeRecord> records;
  for (const auto& [key, j] : by_key) records.push_back(episode_from_json(j));
  const DifficultySummary d = summarize_difficulty(records, read_scene_difficulty(kRun / "scenes.jsonl"));
  std::ifstream in(kRun / "correlation.json");
  const nlohmann::json corr = nlohmann::json::parse(in);
  double scipy = 0;
  for (const auto& m : corr.at("metrics"))
    if (m.at("metric") == "view_best_depth") scipy = m.at("spearman").get<double>();
  ASSERT_EQ(d.variants.size(), 1u);
  EXPECT_EQ(d.variants[0].variant, corr.at("variant").get<std::string>());
  EXPECT_EQ(d.variants[0].scenes, corr.at("scenes").get<std::uint64_t>());
  EXPECT_NEAR(d.variants[0].spearman, scipy, 1e-12);
  EXPECT_EQ(d.scenes, 48u);
  std::uint64_t episodes = 0;
  for (const auto& t : d.terciles) EXPECT_EQ(t.scenes, 16u);
  for (const auto& r : d.variants[0].success) episodes += r.n;
  EXPECT_EQ(episodes, records.size());
  // Easier thirds succeed more often (view_best_depth orders them).
  EXPECT_GT(d.variants[0].success[0].rate, d.variants[0].success[1].rate);
  EXPECT_GT(d.variants[0].success[1].rate, d.variants[0].success[2].rate);
}

}  // namespace
}  // namespace rappids
