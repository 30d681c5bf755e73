// Scene difficulty in the reports: Spearman's rho against brute-force
// ranks, the tercile join against a direct count over constructed scenes,
// the lines' reader and its errors, and the tables: unchanged without
// difficulty, the two difficulty tables appended with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "metrics/difficulty_summary.hpp"
#include "metrics/report.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

/// Brute-force rho: ranks by counting (ties: the mean of the ranks they span), then Pearson.
double brute_spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const auto ranks = [](const std::vector<double>& v) {
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      double below = 0, equal = 0;
      for (double w : v) {
        below += w < v[i];
        equal += w == v[i];
      }
      r[i] = below + (equal + 1) / 2;
    }
    return r;
  };
  const std::vector<double> a = ranks(x), b = ranks(y);
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(DifficultySummary, SpearmanEqualsBruteForceWithAndWithoutTies) {
  Rng rng(derive_seed({3, 9}));
  for (int k = 0; k < 300; ++k) {
    const std::size_t n = 3 + rng.below(40);
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = k % 2 ? rng.uniform(0, 1) : std::floor(rng.uniform(0, 5));  // odd k: no ties
      y[i] = std::floor(rng.uniform(0, 9)) / 8;                           // success rates of 8 episodes
    }
    const double expected = brute_spearman(x, y);
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(spearman_rho(x, y)));
      continue;
    }
    EXPECT_NEAR(spearman_rho(x, y), expected, 1e-12) << "case " << k;
  }
  // Without ties rho = 1 - 6 sum d^2 / (n (n^2 - 1)).
  const std::vector<double> x = {1, 2, 3, 4, 5, 6}, y = {2, 1, 4, 3, 6, 5};
  EXPECT_NEAR(spearman_rho(x, y), 1 - 6.0 * 6 / (6 * 35), 1e-12);
  EXPECT_TRUE(std::isnan(spearman_rho({1, 2}, {1, 2})));
  EXPECT_TRUE(std::isnan(spearman_rho({1, 2, 3}, {4, 4, 4})));
}

EpisodeRecord record(const std::string& variant, const std::string& set, std::uint64_t seed, std::uint64_t episode,
                     EpisodeEnd end) {
  EpisodeRecord e;
  e.variant = variant;
  e.scene_set = set;
  e.scene_seed = seed;
  e.episode = episode;
  e.end = end;
  return e;
}

SceneDifficultyLine line(const std::string& set, std::uint64_t seed, std::optional<double> value) {
  SceneDifficultyLine l;
  l.scene_set = set;
  l.scene_seed = seed;
  l.density = set == "mesh" ? std::nullopt : std::optional<double>(0.1 * static_cast<double>(set.size()));
  l.metrics["view_best_depth"] = value;
  l.metrics["tortuosity"] = 1.0;
  return l;
}

struct Constructed {
  std::vector<EpisodeRecord> episodes;
  std::vector<SceneDifficultyLine> lines;
  // Per variant and scene: reached / results, and the scene's value.
  std::map<std::string, std::map<std::pair<std::string, std::uint64_t>, std::pair<int, int>>> outcome;
  std::map<std::pair<std::string, std::uint64_t>, double> value;
};

/// 10 scenes with values in 3 sets (one a mesh set), two variants, 4
/// episodes per scene with success depending on the value, plus error
/// episodes, a scene without a line and one whose value is null.
Constructed constructed() {
  Constructed c;
  Rng rng(derive_seed({4, 2}));
  const std::vector<std::string> sets = {"ab", "abc", "mesh"};
  std::uint64_t seed = 1;
  for (const std::string& set : sets) {
    for (int k = 0; k < 4; ++k, ++seed) {
      const bool without_line = set == "abc" && k == 3;
      const bool null_value = set == "mesh" && k == 3;
      const double v = rng.uniform(0.5, 9.5);
      if (!without_line) c.lines.push_back(line(set, seed, null_value ? std::nullopt : std::optional<double>(v)));
      if (!without_line && !null_value) c.value[{set, seed}] = v;
      for (const std::string variant : {"paper", "rappids"}) {
        for (std::uint64_t e = 0; e < 4; ++e) {
          const bool reached = rng.uniform() < v / (variant == "paper" ? 10.0 : 20.0);
          c.episodes.push_back(record(variant, set, seed, e, reached ? EpisodeEnd::kReached : EpisodeEnd::kTimeout));
          auto& o = c.outcome[variant][{set, seed}];
          o.first += reached;
          ++o.second;
        }
        c.episodes.push_back(record(variant, set, seed, 9, EpisodeEnd::kError));  // in nothing
      }
    }
  }
  c.lines.push_back(line("other", 99, 3.0));  // a line without records: ignored
  return c;
}

TEST(DifficultySummary, TercilesAndCorrelationsEqualADirectCount) {
  const Constructed c = constructed();
  const DifficultySummary d = summarize_difficulty(c.episodes, c.lines);
  EXPECT_EQ(d.metric, "view_best_depth");
  EXPECT_EQ(d.scenes, 12u);
  EXPECT_EQ(d.scenes_without_line, 1u);
  EXPECT_EQ(d.scenes_without_value, 1u);
  // The 10 valued scenes from easiest (highest value) to hardest: 4, 3, 3.
  std::vector<std::pair<double, std::pair<std::string, std::uint64_t>>> ranked;
  for (const auto& [scene, v] : c.value) ranked.push_back({-v, scene});
  std::sort(ranked.begin(), ranked.end());
  ASSERT_EQ(ranked.size(), 10u);
  const std::size_t cut[4] = {0, 4, 7, 10};
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_EQ(d.terciles[t].scenes, cut[t + 1] - cut[t]);
    EXPECT_EQ(d.terciles[t].metric_max, -ranked[cut[t]].first);
    EXPECT_EQ(d.terciles[t].metric_min, -ranked[cut[t + 1] - 1].first);
  }
  ASSERT_EQ(d.variants.size(), 2u);
  for (const VariantDifficulty& v : d.variants) {
    std::vector<double> x, y;
    for (std::size_t t = 0; t < 3; ++t) {
      int k = 0, n = 0;
      for (std::size_t r = cut[t]; r < cut[t + 1]; ++r) {
        const auto o = c.outcome.at(v.variant).at(ranked[r].second);
        k += o.first;
        n += o.second;
      }
      EXPECT_EQ(v.success[t].k, static_cast<std::uint64_t>(k)) << v.variant << " tercile " << t;
      EXPECT_EQ(v.success[t].n, static_cast<std::uint64_t>(n)) << v.variant << " tercile " << t;
    }
    for (const auto& [scene, value] : c.value) {
      const auto o = c.outcome.at(v.variant).at(scene);
      x.push_back(value);
      y.push_back(o.first / static_cast<double>(o.second));
    }
    EXPECT_EQ(v.scenes, 10u);
    EXPECT_NEAR(v.spearman, brute_spearman(x, y), 1e-12) << v.variant;
  }
  // Per scene set: its scenes, the metric over those with a value, the density of forest sets.
  ASSERT_EQ(d.sets.size(), 3u);
  EXPECT_EQ(d.sets[0].scene_set, "ab");
  EXPECT_EQ(d.sets[1].scenes, 4u);
  EXPECT_EQ(d.sets[1].metric.n, 3u);
  EXPECT_NEAR(d.sets[1].density.mean, 0.3, 1e-12);
  EXPECT_EQ(d.sets[2].metric.n, 3u);
  EXPECT_EQ(d.sets[2].density.n, 0u);  // the mesh set has no density
  double sum = 0;
  for (const auto& [scene, v] : c.value)
    if (scene.first == "ab") sum += v;
  EXPECT_NEAR(d.sets[0].metric.mean, sum / 4, 1e-12);

  // "higher is harder" reverses the order.
  DifficultySummaryOptions o;
  o.higher_is_harder = true;
  const DifficultySummary r = summarize_difficulty(c.episodes, c.lines, o);
  EXPECT_EQ(r.terciles[0].metric_min, -ranked.back().first);
  EXPECT_EQ(r.variants[0].success[0].n + r.variants[0].success[1].n + r.variants[0].success[2].n,
            d.variants[0].success[0].n + d.variants[0].success[1].n + d.variants[0].success[2].n);
}

TEST(DifficultySummary, AnUnknownMetricNamesTheOnesThereAre) {
  const Constructed c = constructed();
  DifficultySummaryOptions o;
  o.metric = "view_bets_depth";
  try {
    summarize_difficulty(c.episodes, c.lines, o);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("view_bets_depth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tortuosity, view_best_depth"), std::string::npos) << e.what();
  }
}

fs::path temp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("rappids_difficulty_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(DifficultySummary, ReadsLinesAndNamesTheBadOne) {
  const std::string good =
      R"({"schema":"rappids-bench.scene-difficulty.v1","suite":"s","scene_set":"a","scene_seed":3,"density":0.1,)"
      R"("config":{},"metrics":{"view_best_depth":4.5,"tortuosity":null}})";
  const std::string mesh =
      R"({"schema":"rappids-bench.scene-difficulty.v1","suite":"s","scene_set":"m","scene_seed":1,"density":null,)"
      R"("config":{},"metrics":{"view_best_depth":2}})";
  const fs::path p = temp_file("good.jsonl", good + "\n\n" + mesh + "\n");
  const auto lines = read_scene_difficulty(p);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].scene_set, "a");
  EXPECT_EQ(lines[0].scene_seed, 3u);
  EXPECT_EQ(lines[0].density, 0.1);
  EXPECT_EQ(lines[0].metrics.at("view_best_depth"), 4.5);
  EXPECT_FALSE(lines[0].metrics.at("tortuosity").has_value());
  EXPECT_FALSE(lines[1].density.has_value());
  fs::remove(p);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {good + "\n{not json\n", ":2: not JSON"},
      {R"({"schema":"other","scene_set":"a","scene_seed":1,"metrics":{}})", ":1: not a rappids-bench.scene-difficulty.v1"},
      {R"({"schema":"rappids-bench.scene-difficulty.v1","scene_seed":1,"metrics":{}})", ":1: bad field"},
      {R"({"schema":"rappids-bench.scene-difficulty.v1","scene_set":"a","scene_seed":1,"metrics":{"x":"y"}})",
       ":1: bad field: metric 'x'"},
      {good + "\n" + good + "\n", ":2: scene a/s3 given twice"}};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const fs::path b = temp_file("bad" + std::to_string(i), bad[i].first);
    try {
      read_scene_difficulty(b);
      ADD_FAILURE() << "no error for case " << i;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(b.string() + bad[i].second), std::string::npos) << e.what();
    }
    fs::remove(b);
  }
  EXPECT_THROW(read_scene_difficulty("/nonexistent/scenes.jsonl"), std::runtime_error);
}

TEST(DifficultySummary, TablesWithoutDifficultyAreUnchangedAndWithItGainTwoTables) {
  const Constructed c = constructed();
  std::vector<EpisodeRecord> eps = c.episodes;
  for (auto& e : eps)
    if (e.end == EpisodeEnd::kReached) e.time_to_goal_s = 10.0;
  SummaryOptions so;
  so.bootstrap.resamples = 50;
  const Summary s = summarize(eps, so);
  const nlohmann::json prov = {{"git_commit", "abc"}};
  const DifficultySummary d = summarize_difficulty(eps, c.lines);
  const std::string plain = tables_markdown(s, prov), with = tables_markdown(s, prov, &d);
  EXPECT_EQ(tables_markdown(s, prov, nullptr), plain);
  ASSERT_GT(with.size(), plain.size());
  EXPECT_EQ(with.substr(0, plain.size()), plain);  // appended, nothing before it changed
  const std::string added = with.substr(plain.size());
  EXPECT_NE(added.find("### Scene difficulty by scene set (view_best_depth, from scenes.jsonl)"), std::string::npos);
  EXPECT_NE(added.find("### Success by difficulty tercile of view_best_depth (all scene sets)"), std::string::npos);
  EXPECT_NE(added.find("easiest third: 4 scenes"), std::string::npos) << added;
  EXPECT_NE(added.find("Left out: 1 of 12 scenes without a line in scenes.jsonl, 1 whose view_best_depth is null"),
            std::string::npos)
      << added;
  // Each variant's row carries its rates and rho as the summary has them.
  for (const VariantDifficulty& v : d.variants) {
    char rho[32];
    std::snprintf(rho, sizeof rho, "%.3f (10)", v.spearman);
    EXPECT_NE(added.find("| " + v.variant + " |"), std::string::npos);
    EXPECT_NE(added.find(rho), std::string::npos) << rho << "\n" << added;
  }
  const std::string tex_plain = tables_latex(s, prov), tex = tables_latex(s, prov, &d);
  EXPECT_EQ(tex.substr(0, tex_plain.size()), tex_plain);
  EXPECT_NE(tex.find("Spearman $\\rho$ (scenes)"), std::string::npos);
}

}  // namespace
}  // namespace rappids
