// The Monte-Carlo check harness (bench/harness/monte_carlo_check.hpp) and the
// `rappids-bench check` command: synthetic images as documented, the brute
// force against a naive all-pixel scan, small runs of the three tests (counts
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

#include "bench/harness/monte_carlo_check.hpp"
#include "planners/velocity_admissibility.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

/// The D435i's field of view at 80x60.
PinholeIntrinsics small_camera() { return PinholeIntrinsics{}.resized(80, 60); }

TEST(SyntheticImage, VerticalStripHasTheDocumentedWidth) {
  const PinholeIntrinsics K;
  SyntheticImageSpec spec;
  spec.obstacles = 1;
  spec.vertical = true;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    const DepthImage img = make_synthetic_image(K, spec, rng);
    std::set<std::uint16_t> depths;
    int min_cols = K.width, max_cols = 0, first = -1;
    for (int y = 0; y < K.height; ++y) {
      int cols = 0;
      for (int x = 0; x < K.width; ++x)
        if (img.at(x, y) != 0) {
          depths.insert(img.at(x, y));
          ++cols;
          if (y == 0 && first < 0) first = x;
        }
      min_cols = std::min(min_cols, cols);
      max_cols = std::max(max_cols, cols);
    }
    ASSERT_EQ(depths.size(), 1u) << seed;
    const double d = *depths.begin() * 1e-3;
    EXPECT_GE(d, spec.depth_min - 5e-4);
    EXPECT_LE(d, spec.depth_max + 5e-4);
    // Every row holds the same run of columns: f w / d wide (clipped at the border).
    EXPECT_EQ(min_cols, max_cols) << seed;
    const double width_px = K.fx * spec.width / d;
    if (first > 0 && first + width_px + 1 < K.width) {
      EXPECT_NEAR(max_cols, width_px, 1.0) << seed;
    }
  }
}

TEST(SyntheticImage, RandomStripsAreDeterministicAndInRange) {
  const PinholeIntrinsics K;
  const SyntheticImageSpec spec;
  Rng a(7), b(7), c(8);
  const DepthImage ia = make_synthetic_image(K, spec, a), ib = make_synthetic_image(K, spec, b),
                   ic = make_synthetic_image(K, spec, c);
  EXPECT_EQ(ia.mm, ib.mm);
  EXPECT_NE(ia.mm, ic.mm);
  std::set<std::uint16_t> depths;
  long painted = 0;
  for (std::uint16_t v : ia.mm)
    if (v != 0) {
      depths.insert(v);
      ++painted;
    }
  EXPECT_LE(depths.size(), 2u);  // two fronto-parallel strips
  EXPECT_GT(painted, 0);
  EXPECT_LT(painted, static_cast<long>(ia.mm.size()));  // background stays 0
  for (std::uint16_t v : depths) {
    EXPECT_GE(v, 1500);
    EXPECT_LE(v, 3000);
  }
}

// Naive reference: every pixel, exact distances from p to its observed point
// and to its occluded ray (z-depth from occ on), in z-depth coordinates.
struct Naive {
  double point = std::numeric_limits<double>::infinity();
  double occluded = std::numeric_limits<double>::infinity();
};
Naive naive_distances(const DepthImage& img, const PinholeIntrinsics& K, NoReturnPolicy policy,
                      const Eigen::Vector3d& p) {
  Naive n;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      double d = img.depth_m(x, y), occ = d;
      bool has_point = d > 0.0;
      if (d == 0.0) {
        if (policy == NoReturnPolicy::kFreeToMaxRange) {
          occ = K.max_range;
        } else {
          occ = d = K.min_range;
          has_point = true;
        }
      }
      const Eigen::Vector3d dir = K.back_project(x + 0.5, y + 0.5, 1.0);  // z = 1
      if (has_point) n.point = std::min(n.point, (d * dir - p).norm());
      const double z = std::max(occ, p.dot(dir) / dir.squaredNorm());
      n.occluded = std::min(n.occluded, (z * dir - p).norm());
    }
  return n;
}

DepthImage small_scene(const PinholeIntrinsics& K, Rng& rng) {
  SyntheticImageSpec spec;
  spec.obstacles = 1 + static_cast<int>(rng.below(3));
  spec.width = rng.uniform(0.1, 0.5);
  DepthImage img = make_synthetic_image(K, spec, rng);
  if (rng.uniform() < 0.5)  // a far wall behind, with a few holes
    for (auto& v : img.mm)
      if (v == 0 && rng.uniform() > 0.05) v = 6000;
  return img;
}

TEST(DepthImageBruteForce, BallMatchesNaiveScan) {
  const PinholeIntrinsics K = small_camera();
  Rng rng(3);
  int hits = 0, misses = 0;
  for (int s = 0; s < 30; ++s) {
    const DepthImage img = small_scene(K, rng);
    const NoReturnPolicy policy = s % 2 ? NoReturnPolicy::kFreeToMaxRange : NoReturnPolicy::kOccupiedAtMinRange;
    const DepthImageBruteForce bf(img, K, policy);
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d p = K.back_project(rng.uniform(-10, 90), rng.uniform(-10, 70), rng.uniform(1.0, 4.0));
      const double R = rng.uniform(0.2, 0.7);
      const Naive n = naive_distances(img, K, policy, p);
      const auto h = bf.ball(p, R);
      if (std::abs(n.point - R) > 1e-9) {
        EXPECT_EQ(h.point, n.point < R) << s << " " << k;
      }
      if (std::abs(n.occluded - R) > 1e-9) {
        EXPECT_EQ(h.occluded, n.occluded < R) << s << " " << k;
      }
      (h.point ? hits : misses)++;
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 50);
}

TEST(DepthImageBruteForce, ClassifyMatchesNaiveSampling) {
  const PinholeIntrinsics K = small_camera();
  MonteCarloCheckConfig cfg;
  Rng rng(5);
  const double r = 0.46, m = 1.0, margin = 3.0;
  int compared = 0, free = 0;
  for (int s = 0; s < 6; ++s) {
    const DepthImage img = small_scene(K, rng);
    const NoReturnPolicy policy = s % 3 == 2 ? NoReturnPolicy::kOccupiedAtMinRange : NoReturnPolicy::kFreeToMaxRange;
    const DepthImageBruteForce bf(img, K, policy);
    const CheckInitialState st = draw_check_state(cfg.trajectories, rng);
    for (const Trajectory& t : draw_check_trajectories(cfg.trajectories, K, st, 12, rng)) {
      // Naive: <= 4 mm of path between samples, every pixel.
      double dp = std::numeric_limits<double>::infinity(), dq = dp, border = dp;
      const double vmax = max_abs_axis_velocity(t).norm() + 1e-9;
      for (double tt = 0.0; tt <= t.duration(); tt += 0.004 / vmax) {
        const Eigen::Vector3d p = t.position(tt);
        if (p.z() < m) continue;
        const Eigen::Vector2d uv = K.project(p);
        border = std::min({border, uv.x() - margin, K.width - margin - uv.x(), uv.y() - margin,
                           K.height - margin - uv.y()});
        const Naive n = naive_distances(img, K, policy, p);
        dp = std::min(dp, n.point);
        dq = std::min(dq, n.occluded);
      }
      const auto v = bf.classify(t, r, m, margin, margin);
      // Compare away from the tolerance band of the sampling (+-1 cm, +-0.5 px).
      if (std::abs(border) > 0.5) {
        EXPECT_EQ(v.in_fov, border >= 0.0);
      }
      if (std::abs(dp - r) > 0.01) {
        EXPECT_EQ(v.clear_of_points, dp >= r) << s << " " << dp;
      }
      if (std::abs(dq - r) > 0.01) {
        EXPECT_EQ(v.clear_of_occlusion, dq >= r) << s << " " << dq;
      }
      ++compared;
      free += v.free() ? 1 : 0;
    }
  }
  EXPECT_EQ(compared, 72);
  EXPECT_GT(free, 5);
  EXPECT_LT(free, compared - 5);
}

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
