// The Monte-Carlo check harness (bench/checks/monte_carlo_check.hpp) and the
// `rappids-bench check` command (the synthetic images and the brute force
// have their tests in planners/testing/test): small runs of the three tests (counts
// add up, the budget curve's median does not decrease, zero false frees),
// determinism except timing fields, and the CLI's JSON files.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/checks/monte_carlo_check.hpp"
#include "planners/velocity_admissibility.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

MonteCarloCheckConfig small_config() {
  MonteCarloCheckConfig c;
  c.scenes = 4;
  c.timing_trajectories = 400;
  c.conservativeness_trajectories = 150;
  c.budgets_s = {3e-4, 3e-3, 3e-2};  // a decade apart: robust to timing noise
  c.max_pyramids = {1, 5, -1};
  return c;
}

TEST(MonteCarloCheck, ConfigDefaultsAndValidation) {
  MonteCarloCheckConfig c;
  EXPECT_NO_THROW(c.validate());
  ASSERT_EQ(c.budgets_s.size(), 20u);
  EXPECT_DOUBLE_EQ(c.budgets_s.front(), 1e-4);
  EXPECT_DOUBLE_EQ(c.budgets_s.back(), 5e-2);
  for (std::size_t i = 2; i < c.budgets_s.size(); ++i)
    EXPECT_NEAR(c.budgets_s[i] / c.budgets_s[i - 1], c.budgets_s[1] / c.budgets_s[0], 1e-9);
  EXPECT_EQ(c.collision.planning_radius, 0.46);
  EXPECT_EQ(c.collision.min_check_distance, 1.0);
  auto expect_named = [](MonteCarloCheckConfig bad, const std::string& field) {
    try {
      bad.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  MonteCarloCheckConfig b = c;
  b.scenes = 0;
  expect_named(b, "scenes");
  b = c;
  b.max_pyramids = {0};
  expect_named(b, "max_pyramids");
  b = c;
  b.synthetic.width = -1;
  expect_named(b, "width");
  b = c;
  b.forest.preset = "jungle";
  expect_named(b, "jungle");
  b = c;
  b.trajectories.fov_margin = 0.7;
  expect_named(b, "fov_margin");
  EXPECT_THROW(check_scene_source_from_string("forests"), std::invalid_argument);
  EXPECT_THROW(check_reference("speed"), std::invalid_argument);
}

// The specs' validate() reports through scenes/check.hpp: "<Struct>.<field>
// <requirement>, got <value>", the value in its shortest form.
TEST(MonteCarloCheck, MessagesGiveFieldRequirementAndShortestValue) {
  auto message = [](const auto& config) {
    try {
      config.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  MonteCarloCheckConfig pyramids;
  pyramids.max_pyramids = {1, 0};
  EXPECT_EQ(message(pyramids), "MonteCarloCheckConfig.max_pyramids[1] must be -1 (unlimited) or > 0, got 0");
  MonteCarloCheckConfig spacing;
  spacing.brute_force_spacing = 0.25;
  EXPECT_EQ(message(spacing), "MonteCarloCheckConfig.brute_force_spacing must be in (0, 0.1], got 0.25");
  MonteCarloCheckConfig scenes;
  scenes.scenes = 0;
  EXPECT_EQ(message(scenes), "MonteCarloCheckConfig.scenes must be >= 1, got 0");
  CheckTrajectoryDistribution t;
  t.fov_margin = 0.75;
  EXPECT_EQ(message(t), "CheckTrajectoryDistribution.fov_margin must be in [0, 0.5), got 0.75");  // not 0.750000
  ForestViewSpec f;
  f.y_half = -0.5;
  EXPECT_EQ(message(f), "ForestViewSpec.y_half must be finite and >= 0, got -0.5");
}

TEST(MonteCarloCheck, ScenesAreDeterministic) {
  const MonteCarloCheckConfig c = small_config();
  for (CheckSceneSource s : {CheckSceneSource::kSynthetic, CheckSceneSource::kForest}) {
    const CheckScene a = make_check_scene(s, c, 2), b = make_check_scene(s, c, 2), d = make_check_scene(s, c, 3);
    EXPECT_EQ(a.depth.mm, b.depth.mm) << to_string(s);
    EXPECT_NE(a.depth.mm, d.depth.mm) << to_string(s);
  }
  // Forest views: level, looking along +x, 1 m above the ground, mostly returns.
  const CheckScene f = make_check_scene(CheckSceneSource::kForest, c, 0);
  EXPECT_LT((f.X_WC.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((f.X_WC.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(f.X_WC.translation().z(), 1.0, 1e-9);  // flat ground of the presets
  const long returns = std::count_if(f.depth.mm.begin(), f.depth.mm.end(), [](std::uint16_t v) { return v != 0; });
  EXPECT_GT(returns, static_cast<long>(f.depth.mm.size()) / 3);
}

void expect_conservativeness_consistent(const ConservativenessCheckResult& r, const MonteCarloCheckConfig& c) {
  ASSERT_EQ(r.caps.size(), c.max_pyramids.size());
  for (const ConservativenessCapResult& cap : r.caps) {
    const long n = static_cast<long>(c.scenes) * c.conservativeness_trajectories;
    EXPECT_EQ(cap.trajectories, n);
    EXPECT_EQ(cap.pyramids.size(), static_cast<std::size_t>(c.scenes));
    if (cap.max_pyramids > 0) {
      for (double p : cap.pyramids) EXPECT_LE(p, cap.max_pyramids);
    }
    for (const ConservativenessTally* t : {&cap.points, &cap.occlusion}) {
      EXPECT_EQ(t->false_free, 0) << "max_pyramids " << cap.max_pyramids;
      // called free + called collision = all; called free = truly free - free called collision + false free.
      EXPECT_EQ(cap.called_free + t->free_called_collision + t->collision_called_collision, n);
      EXPECT_EQ(cap.called_free, t->truly_free - t->free_called_collision + t->false_free);
      EXPECT_GE(t->share_of_free_called_collision(), 0.0);
      EXPECT_LE(t->share_of_free_called_collision(), 1.0);
    }
    EXPECT_LE(cap.occlusion.truly_free, cap.points.truly_free);  // the stricter definition
  }
  EXPECT_TRUE(r.false_free_examples.empty());
}

TEST(MonteCarloCheck, ConservativenessCountsAddUpAndNoFalseFree) {
  const MonteCarloCheckConfig c = small_config();
  for (CheckSceneSource s : {CheckSceneSource::kSynthetic, CheckSceneSource::kForest}) {
    const ConservativenessCheckResult r = run_conservativeness_check(s, c);
    expect_conservativeness_consistent(r, c);
    EXPECT_GT(r.caps.back().points.truly_free, 0) << to_string(s);
    EXPECT_GT(r.caps.back().called_free, 0) << to_string(s);
    // Deterministic: the same seed gives the same JSON, another seed another.
    EXPECT_EQ(to_json(run_conservativeness_check(s, c)), to_json(r)) << to_string(s);
    MonteCarloCheckConfig c2 = c;
    c2.seed = 2;
    EXPECT_NE(to_json(run_conservativeness_check(s, c2))["caps"], to_json(r)["caps"]) << to_string(s);
  }
}

TEST(MonteCarloCheck, ConservativenessDropoutPolicyAndNoFovClearance) {
  MonteCarloCheckConfig c = small_config();
  c.collision.no_return = NoReturnPolicy::kOccupiedAtMinRange;
  c.collision.fov_clearance = 0.0;
  expect_conservativeness_consistent(run_conservativeness_check(CheckSceneSource::kSynthetic, c), c);
}

TEST(MonteCarloCheck, TimingIsSane) {
  const MonteCarloCheckConfig c = small_config();
  for (CheckSceneSource s : {CheckSceneSource::kSynthetic, CheckSceneSource::kForest}) {
    const TimingCheckResult r = run_timing_check(s, c);
    ASSERT_EQ(r.ns_per_check.size(), static_cast<std::size_t>(c.scenes));
    for (int i = 0; i < c.scenes; ++i) {
      EXPECT_GT(r.ns_per_check[i], 0.0);
      EXPECT_LT(r.ns_per_check[i], 1e6);
      EXPECT_GE(r.pyramids[i], 0.0);
      EXPECT_GE(r.free_fraction[i], 0.0);
      EXPECT_LE(r.free_fraction[i], 1.0);
    }
    const nlohmann::json j = to_json(r);
    EXPECT_EQ(j["scenes"], c.scenes);
    EXPECT_EQ(j["trajectories_per_scene"], c.timing_trajectories);
    EXPECT_EQ(j["per_scene"]["pyramids"].size(), static_cast<std::size_t>(c.scenes));
  }
}

TEST(MonteCarloCheck, BudgetMedianDoesNotDecrease) {
  const MonteCarloCheckConfig c = small_config();
  for (CheckSceneSource s : {CheckSceneSource::kSynthetic, CheckSceneSource::kForest}) {
    const BudgetCheckResult r = run_budget_check(s, c);
    const nlohmann::json j = to_json(r);
    ASSERT_EQ(j["candidates_median"].size(), c.budgets_s.size());
    EXPECT_EQ(j["budgets_s"], c.budgets_s);
    for (std::size_t k = 0; k < c.budgets_s.size(); ++k) {
      EXPECT_EQ(r.candidates[k].size(), static_cast<std::size_t>(c.scenes));
      for (double n : r.candidates[k]) EXPECT_GE(n, k + 1 == c.budgets_s.size() ? 1.0 : 0.0);
      if (k > 0) {
        EXPECT_GE(j["candidates_median"][k].get<double>(), j["candidates_median"][k - 1].get<double>())
            << to_string(s) << " budget " << c.budgets_s[k];
      }
    }
  }
}

// ---- the CLI ----------------------------------------------------------------

std::string binary() {
  if (const char* dir = std::getenv("RAPPIDS_BINARY_DIR")) return std::string(dir) + "/bench/rappids-bench";
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : (self.parent_path() / "rappids-bench").string();
}

int run_cli(const std::string& args, const fs::path& dir) {
  std::string cmd = "'";
  cmd.append(binary()).append("' check ").append(args);
  cmd.append(" > '").append((dir / "stdout.txt").string()).append("' 2> '").append((dir / "stderr.txt").string()).append("'");
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CliCheck, WritesOneJsonPerTestWithProvenanceAndReference) {
  ASSERT_TRUE(fs::exists(binary())) << binary() << " is not built";
  const fs::path dir = fs::temp_directory_path() / ("rappids_cli_check_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_cli("--scenes-count 2 --trajectories 50 --timing-trajectories 200 --seed 4 --out '" + out.string() + "'",
                    dir),
            0);
  for (const char* test : {"timing", "budget", "conservativeness"}) {
    std::ifstream in(out / (std::string("check_") + test + ".json"));
    ASSERT_TRUE(in.good()) << test;
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["test"], test);
    EXPECT_TRUE(j["provenance"].contains("git_commit"));
    EXPECT_NE(j["provenance"]["command"].get<std::string>().find("--seed 4"), std::string::npos);
    EXPECT_TRUE(j["reference"].is_object());
    EXPECT_TRUE(j["results"].contains("synthetic"));
    EXPECT_TRUE(j["results"].contains("forest"));
    EXPECT_EQ(j["config"]["synthetic"]["seed"], 4);
  }
  std::ifstream in(out / "check_conservativeness.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* s : {"synthetic", "forest"}) {
    EXPECT_EQ(j["results"][s]["false_free_total"], 0);
    EXPECT_EQ(j["results"][s]["caps"].size(), 7u);
    EXPECT_EQ(j["results"][s]["caps"][0]["trajectories"], 2 * 50);
  }
  std::ifstream so(dir / "stdout.txt");
  const std::string text((std::istreambuf_iterator<char>(so)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("conservativeness"), std::string::npos);
  // Bad arguments fail with a message.
  EXPECT_NE(run_cli("--scenes trees --out '" + out.string() + "'", dir), 0);
  EXPECT_NE(run_cli("--tests speed --out '" + out.string() + "'", dir), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rappids
