// Sweeps in suites (suite_sweep.hpp) and the compute keys of suites
// (planner.platform, planner.max_model_time_s, episode.planner_latency):
// grid names, order, seeds paired across the grid, the values in place,
// and the errors.
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "bench/harness/platform_profile_json.hpp"
#include "bench/harness/suite.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

SuiteError parse_error(const std::string& text) {
  try {
    parse_suite(text, "inline.yaml");
  } catch (const SuiteError& e) {
    return e;
  }
  ADD_FAILURE() << "no SuiteError for:\n" << text;
  return SuiteError("inline.yaml", 0, 0, "", "", "none");
}

const char* kGrid = R"(suite: grid
scene_sets:
  - name: forest
    family: medium
    seeds: 3
    sweep: {density: [0.05, 0.1, 0.2], episode.camera.width: [320, 640]}
  - name: plain
    density: 0.02
    seeds: 2
variants:
  - rappids
  - {name: paper, base: paper, sweep: {v_max: [2, 4.5]}}
)";

TEST(SuiteSweep, GridNamesOrderAndValues) {
  const Suite s = parse_suite(kGrid, "inline.yaml");
  std::vector<std::string> names;
  for (const SuiteSceneSet& set : s.scene_sets) names.push_back(set.name);
  // The first key varies slowest; unswept sets stay as they are.
  EXPECT_EQ(names, (std::vector<std::string>{"forest.density-0.05.width-320", "forest.density-0.05.width-640",
                                             "forest.density-0.1.width-320", "forest.density-0.1.width-640",
                                             "forest.density-0.2.width-320", "forest.density-0.2.width-640", "plain"}));
  const double densities[] = {0.05, 0.05, 0.1, 0.1, 0.2, 0.2};
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(s.scene_sets[i].spec.density, densities[i]) << names[i];
    EXPECT_EQ(s.scene_sets[i].base.camera.intrinsics.width, i % 2 == 0 ? 320 : 640) << names[i];
    EXPECT_EQ(s.scene_sets[i].seeds, 3u);
    EXPECT_EQ(s.scene_sets[i].seed_name, "forest");
  }
  EXPECT_EQ(s.scene_sets[6].seed_name, "");
  ASSERT_EQ(s.variants.size(), 3u);
  EXPECT_EQ(s.variants[0].name, "rappids");
  EXPECT_EQ(s.variants[1].name, "paper.v_max-2");
  EXPECT_EQ(s.variants[2].name, "paper.v_max-4.5");
  EXPECT_DOUBLE_EQ(s.variants[1].v_max_mps, 2.0);
  EXPECT_DOUBLE_EQ(s.variants[2].v_max_mps, 4.5);
  EXPECT_EQ(s.variants[2].sampler, s.variants[1].sampler);  // the rest is the base's
  EXPECT_EQ(s.episode_count(), (6u * 3u + 2u) * 3u);
}

TEST(SuiteSweep, SeedsArePairedAcrossTheGridAndStable) {
  const Suite s = parse_suite(kGrid, "inline.yaml");
  // Every grid point flies the seeds the unswept set would: the episode
  // seed rule applied to the swept set's name.
  const Suite single = parse_suite(R"(suite: grid
scene_sets: [{name: forest, family: medium, seeds: 3}]
variants: [rappids]
)",
                                   "inline.yaml");
  for (std::size_t i = 0; i < 6; ++i)
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
      EXPECT_EQ(s.episode_seed(i, seed, 0), single.episode_seed(0, seed, 0)) << s.scene_sets[i].name;
  EXPECT_NE(s.episode_seed(6, 1, 0), s.episode_seed(0, 1, 0));  // another set, other seeds
  // Keys carry the grid point names; every (grid point, seed, variant) once.
  std::set<std::string> keys;
  for (const SuiteEpisode& e : s.episodes()) keys.insert(e.key);
  EXPECT_EQ(keys.size(), s.episode_count());
  EXPECT_TRUE(keys.count("forest.density-0.1.width-640/s2/e0/paper.v_max-4.5"));
  // Names and seeds do not depend on what else the suite holds: a grid
  // point's seeds stay when a value is added to the sweep.
  std::string wider = kGrid;
  wider.replace(wider.find("[0.05, 0.1, 0.2]"), 16, "[0.02, 0.05, 0.1, 0.2]");
  const Suite w = parse_suite(wider, "inline.yaml");
  EXPECT_EQ(w.scene_sets[2].name, "forest.density-0.05.width-320");
  EXPECT_EQ(w.episode_seed(2, 1, 0), s.episode_seed(0, 1, 0));
  // The provenance names the seed source of grid points only.
  const nlohmann::json j = s.to_json();
  EXPECT_EQ(j["scene_sets"][0]["seed_name"], "forest");
  EXPECT_FALSE(j["scene_sets"][6].contains("seed_name"));
}

TEST(SuiteSweep, ErrorsNameTheKeyAndValue) {
  const std::string head = "suite: t\nvariants: [paper]\nscene_sets:\n  - name: a\n    seeds: 1\n";
  struct Case {
    std::string sweep, message;
  };
  const Case cases[] = {
      {"    sweep: [1, 2]\n", "sweep must be a mapping"},
      {"    sweep: {}\n", "sweep must name at least one key"},
      {"    sweep: {seeds: [1, 2]}\n", "sweep key 'seeds' is not a key a sweep may set here"},
      {"    sweep: {colour: [1, 2]}\n", "sweep key 'colour' is not a key a sweep may set here"},
      {"    sweep: {density: 0.1}\n", "sweep values must be a list"},
      {"    sweep: {density: []}\n", "sweep values must list at least one value"},
      {"    sweep: {density: [0.1, 0.1]}\n", "duplicate sweep value"},
      {"    sweep: {density: [[0.1]]}\n", "sweep values must be numbers, booleans or strings"},
      {"    sweep: {density: [\"a b\"]}\n", "sweep value cannot be part of a name"},
      {"    sweep: {planner.candidates: [10], episode.candidates: [5]}\n", "share the name part 'candidates'"},
      {"    density: 0.1\n    sweep: {density: [0.2]}\n", "is also given outside the sweep"},
      {"    sweep: {density: [-1]}\n", "must be finite and >= 0"},  // a bad value is located like any other
      {"    sweep: {planner.candidates: [0]}\n", "must be in [1, 1000000], or -1 (off)"},
      {"    sweep: {density: [0.1, 0.2], episode.time_limit_s: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, "
       "21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, "
       "49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, "
       "77, 78, 79, 80, 81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100]}\n",
       ""},  // 200 points: fine (checked below to parse)
  };
  for (const Case& c : cases) {
    if (c.message.empty()) {
      EXPECT_NO_THROW(parse_suite(head + c.sweep, "inline.yaml"));
      continue;
    }
    const SuiteError e = parse_error(head + c.sweep);
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << c.sweep << " -> " << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  }
  // A grid point colliding with another set's name.
  const SuiteError dup = parse_error(head + "    sweep: {density: [0.1]}\n  - name: a.density-0.1\n    seeds: 1\n");
  EXPECT_NE(std::string(dup.what()).find("duplicate scene set name"), std::string::npos) << dup.what();
  // Variants: only variant keys.
  const SuiteError var = parse_error(
      "suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants:\n  - {name: p, base: paper, sweep: {density: [1]}}\n");
  EXPECT_NE(std::string(var.what()).find("sweep key 'density' is not a key"), std::string::npos) << var.what();
  const SuiteError vv = parse_error(
      "suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants:\n  - {name: p, base: paper, sweep: {v_max: [1, -2]}}\n");
  EXPECT_NE(std::string(vv.what()).find("must be finite and > 0"), std::string::npos) << vv.what();
  EXPECT_EQ(vv.line(), 4);
}

TEST(SuiteCompute, PlatformBudgetAndLatencyKeys) {
  const Suite s = parse_suite(R"(suite: t
scene_sets:
  - {name: a, seeds: 1}
  - {name: b, seeds: 1, planner: {max_model_time_s: 0.004}}
variants: [paper]
episode: {planner_latency: model}
planner: {candidates: -1, max_model_time_s: 0.002, platform: xavier}
)",
                              "inline.yaml");
  const PlannerConfig& p = s.scene_sets[0].base.planner;
  ASSERT_TRUE(p.platform);
  EXPECT_EQ(*p.platform, load_platform_profile(shipped_platforms_dir() / "xavier.json"));
  EXPECT_EQ(p.budget.max_model_time_s, 0.002);
  EXPECT_EQ(p.budget.max_candidates, -1);
  EXPECT_EQ(s.scene_sets[1].base.planner.budget.max_model_time_s, 0.004);
  EXPECT_EQ(s.scene_sets[0].base.settings.planner_latency, PlannerLatencyMode::kModel);
  // A budget in modelled time needs a platform; so does the modelled latency.
  const SuiteError no_platform =
      parse_error("suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants: [paper]\nplanner: {max_model_time_s: 0.002}\n");
  EXPECT_NE(std::string(no_platform.what()).find("needs a platform"), std::string::npos) << no_platform.what();
  // Suites model the latency by default, on xavier unless a platform is named;
  // `none` switches at once and models nothing (no platform, no model time).
  const PlatformProfile xavier = load_platform_profile(shipped_platforms_dir() / "xavier.json");
  for (const char* episode : {"", "episode: {planner_latency: model}\n"}) {
    const Suite d = parse_suite(std::string("suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants: [paper]\n") + episode,
                                "inline.yaml");
    EXPECT_EQ(d.config_for(0, 0).settings.planner_latency, PlannerLatencyMode::kModel) << episode;
    ASSERT_TRUE(d.config_for(0, 0).planner.platform) << episode;
    EXPECT_EQ(*d.config_for(0, 0).planner.platform, xavier) << episode;
  }
  const Suite named = parse_suite(
      "suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants: [paper]\nplanner: {platform: reference}\n", "inline.yaml");
  EXPECT_EQ(named.config_for(0, 0).planner.platform->name, "reference");
  const Suite none = parse_suite(
      "suite: t\nscene_sets:\n  - {name: a, seeds: 1}\n  - {name: b, seeds: 1, episode: {planner_latency: model}}\n"
      "variants: [paper]\nepisode: {planner_latency: none}\n",
      "inline.yaml");
  EXPECT_EQ(none.config_for(0, 0).settings.planner_latency, PlannerLatencyMode::kNone);
  EXPECT_FALSE(none.config_for(0, 0).planner.platform);
  EXPECT_EQ(none.config_for(0, 1).settings.planner_latency, PlannerLatencyMode::kModel) << "a set's own setting wins";
  EXPECT_EQ(none.config_for(0, 1).planner.platform->name, "xavier");
  const SuiteError unknown = parse_error(
      "suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants: [paper]\nplanner: {platform: pentium}\n");
  EXPECT_NE(std::string(unknown.what()).find("no platform profile 'pentium'"), std::string::npos) << unknown.what();
  const SuiteError bad_mode = parse_error(
      "suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants: [paper]\nepisode: {planner_latency: later}\n");
  EXPECT_NE(std::string(bad_mode.what()).find("none | model | measured"), std::string::npos) << bad_mode.what();
  const SuiteError all_off = parse_error(
      "suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants: [paper]\nplanner: {candidates: -1, platform: xavier}\n");
  EXPECT_NE(std::string(all_off.what()).find("may not all be -1"), std::string::npos) << all_off.what();
}

TEST(PlatformProfiles, ShippedProfilesLoadAndXavierIsTheScaledReference) {
  const PlatformProfile ref = load_platform_profile(shipped_platforms_dir() / "reference.json");
  const PlatformProfile xav = load_platform_profile(shipped_platforms_dir() / "xavier.json");
  EXPECT_EQ(ref.name, "reference");
  EXPECT_EQ(xav.name, "xavier");
  EXPECT_FALSE(ref.provenance.empty());
  EXPECT_NE(xav.provenance.find("assum"), std::string::npos) << "the scale factor is stated as an assumption";
  // Every kind scaled by one factor (> 1: an embedded core is slower).
  double factor = -1;
  for (int k = 0; k < kNumCostKinds; ++k) {
    const double r = ref.seconds_per[k], x = xav.seconds_per[k];
    if (r == 0) {
      EXPECT_EQ(x, 0);
      continue;
    }
    if (factor < 0) factor = x / r;
    EXPECT_NEAR(x / r, factor, 1e-9 * factor) << to_string(cost_kind(k));
  }
  EXPECT_GT(factor, 1.0);
  // Round trip and errors that name the key.
  EXPECT_EQ(platform_profile_from_json(to_json(ref)), ref);
  nlohmann::json j = to_json(ref);
  j["seconds_per"].erase("scan_pixel");
  try {
    platform_profile_from_json(j);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seconds_per.scan_pixel is missing"), std::string::npos) << e.what();
  }
  j = to_json(ref);
  j["seconds_per"]["warp_drive"] = 1.0;
  EXPECT_THROW(platform_profile_from_json(j), std::invalid_argument);
  j = to_json(ref);
  j["seconds_per"]["frame"] = -1.0;
  EXPECT_THROW(platform_profile_from_json(j), std::invalid_argument);
}

TEST(SuiteCompute, ShippedComputeSuitesParse) {
  const fs::path suites = fs::path(RAPPIDS_TEST_SOURCE_DIR) / "bench" / "suites";
  const Suite cal = load_suite((suites / "calibrate.yaml").string());
  EXPECT_EQ(cal.scene_sets.size(), 12u);
  EXPECT_EQ(cal.episode_count(), 48u);
  // The budgeted flight flies the paper suite's forests and noise: same key, same seeds.
  const Suite flight = load_suite((suites / "paper_flight_budget.yaml").string());
  const Suite paper = load_suite((suites / "paper.yaml").string());
  EXPECT_EQ(flight.scene_sets[0].name, paper.scene_sets[2].name);
  EXPECT_EQ(flight.scene_sets[0].spec.density, paper.scene_sets[2].spec.density);
  EXPECT_EQ(flight.episode_seed(0, 20, 0), paper.episode_seed(2, 20, 0));
  const EpisodeConfig a = flight.config_for(0, 0), b = paper.config_for(1, 2);
  EXPECT_EQ(flight.variants[0].name, paper.variants[1].name);
  EXPECT_EQ(a.camera.intrinsics.width, b.camera.intrinsics.width);
  EXPECT_EQ(a.settings.planner_latency, PlannerLatencyMode::kModel);
  EXPECT_EQ(a.planner.budget.max_model_time_s, 0.002);
  // The trade-off suites: the grids the issue asks for, paired by seed.
  const Suite speed = load_suite((suites / "tradeoffs_speed.yaml").string());
  EXPECT_EQ(speed.scene_sets.size(), 3u);
  EXPECT_EQ(speed.variants.size(), 15u);
  EXPECT_EQ(speed.episode_count(), 4320u);
  EXPECT_EQ(speed.variants[4].name, "paper.v_max-8");
  const Suite budget = load_suite((suites / "tradeoffs_budget.yaml").string());
  EXPECT_EQ(budget.scene_sets.size(), 18u);
  EXPECT_EQ(budget.episode_count(), 5184u);
  EXPECT_EQ(budget.scene_sets[1].name, "forest.density-0.05.max_model_time_s-0.0005");
  EXPECT_EQ(budget.episode_seed(1, 7, 0), budget.episode_seed(17, 7, 0));
}

}  // namespace
}  // namespace rappids
