// `rappids-bench replay` end to end through the binary: replayed smoke-suite
// episodes match the recorded run (plain and gzipped records), a corrupted
// record is a DIFF naming the key and the field, unknown keys and a run of
// another suite are input errors that run nothing, --frames adds frames that
// are left out of the comparison when the suite records none, and the
// episode files carry what scripts/plot_flight.py reads. Plus the sampling
// rule and the JSON difference locator against their definitions.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/harness/jsonl_file.hpp"
#include "metrics/record_lines.hpp"
#include "bench/harness/replay.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/suite_run.hpp"
#include "bench/test/rappids_bench_process.hpp"


namespace rappids {
namespace {

namespace fs = std::filesystem;

using test_process::kBinary;
using test_process::read_text;
const std::string kSmoke = test_process::shipped_suite("smoke");

// A one-set, one-variant suite that keeps no frames (small camera, short flight).
const char* kTinySuite = R"(suite: tiny
seed: 7
scene_sets:
  - {name: sparse, family: sparse, spec: {length: 14}, seeds: 2}
variants: [paper]
episode: {time_limit_s: 8, goal_distance: 10, camera: {width: 160, height: 120}, record_frames: false}
planner: {candidates: 300}
)";

fs::path fresh_dir(const std::string& name) { return test_process::fresh_dir("replay", name); }

using Result = test_process::Captured;

/// Runs rappids-bench with `args`, capturing stdout and stderr.
Result run(const std::vector<std::string>& args) {
  static int calls = 0;
  return test_process::run_captured(args, fresh_dir("logs_" + std::to_string(calls++)));
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_text(p)); }

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// A copy of a run directory's run.json and records, the records passed through `edit`.
template <class Edit>
fs::path copy_run(const fs::path& from, const std::string& name, Edit edit) {
  const fs::path d = fresh_dir(name);
  fs::create_directories(d);
  fs::copy_file(from / "run.json", d / "run.json");
  std::vector<nlohmann::json> records = read_record_lines(from / "episodes.jsonl");
  for (auto& r : records) edit(r);
  write_jsonl_atomic(d / "episodes.jsonl", records);
  return d;
}

class Replay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    smoke_ = new fs::path(fresh_dir("smoke_run"));
    const Result r = run({"run", kSmoke, "--no-progress", "--out", smoke_->string()});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete smoke_; }
  static fs::path* smoke_;
};
fs::path* Replay::smoke_ = nullptr;

const std::vector<std::string> kKeys{"sparse/s1/e0/rappids", "medium/s2/e0/paper", "sparse/s3/e0/paper"};

TEST_F(Replay, ReplayedEpisodesMatchTheRecordedRun) {
  const fs::path out = fresh_dir("match");
  std::vector<std::string> args{"replay", kSmoke};
  args.insert(args.end(), kKeys.begin(), kKeys.end());
  args.insert(args.end(), {"--out", out.string(), "--compare", smoke_->string()});
  const Result r = run(args);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::map<std::string, nlohmann::json> recorded;
  for (auto& rec : read_record_lines(*smoke_ / "episodes.jsonl")) recorded[rec.at("key")] = rec;
  for (const std::string& key : kKeys) {
    EXPECT_TRUE(contains(r.out, "MATCH " + key)) << r.out;
    const nlohmann::json doc = read_json(out / (episode_file_stem(key) + ".json"));
    EXPECT_EQ(doc.at("replay").at("match"), true);
    // Independently of replay's own comparison: the file's record is the run's, frames included.
    EXPECT_EQ(deterministic_view(doc.at("episode")), deterministic_view(recorded.at(key))) << key;
    EXPECT_FALSE(doc.at("episode").at("frames").empty());
    EXPECT_TRUE(fs::exists(out / (episode_file_stem(key) + ".path_map.png")));
  }
}

TEST_F(Replay, ACorruptedRecordIsADiffNamingTheKeyAndTheField) {
  const fs::path run_dir = copy_run(*smoke_, "corrupt", [](nlohmann::json& r) {
    if (r.at("key") == kKeys[1]) r["path_length_m"] = r.at("path_length_m").get<double>() * (1 + 1e-12);
    if (r.at("key") == kKeys[2]) r["frames"][5]["p_WB_true"][1] = 0.125;
  });
  const fs::path out = fresh_dir("corrupt_out");
  std::vector<std::string> args{"replay", kSmoke};
  args.insert(args.end(), kKeys.begin(), kKeys.end());
  args.insert(args.end(), {"--out", out.string(), "--compare", run_dir.string()});
  const Result r = run(args);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "MATCH " + kKeys[0])) << r.out;
  EXPECT_TRUE(contains(r.out, "DIFF  " + kKeys[1])) << r.out;
  EXPECT_TRUE(contains(r.out, "DIFF  " + kKeys[2])) << r.out;
  EXPECT_TRUE(contains(r.out, "at /path_length_m:")) << r.out;
  EXPECT_TRUE(contains(r.out, "at /frames/5/p_WB_true/1: recorded 0.125")) << r.out;
  const nlohmann::json doc = read_json(out / (episode_file_stem(kKeys[2]) + ".json"));
  EXPECT_EQ(doc.at("replay").at("match"), false);
  EXPECT_EQ(doc.at("replay").at("difference").at("path"), "/frames/5/p_WB_true/1");
}

TEST_F(Replay, GzippedRecordsCompareLikePlainOnes) {
  const fs::path d = fresh_dir("gz");
  fs::create_directories(d);
  fs::copy_file(*smoke_ / "run.json", d / "run.json");
  const std::string cmd = "/bin/gzip -c '" + (*smoke_ / "episodes.jsonl").string() + "' > '" +
                          (d / "episodes.jsonl.gz").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_FALSE(fs::exists(d / "episodes.jsonl"));
  const Result r = run({"replay", kSmoke, kKeys[0], "--out", fresh_dir("gz_out").string(), "--compare", d.string()});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "MATCH " + kKeys[0])) << r.out;
  // The gzip reader returns the plain file's records, exactly the keys asked for.
  std::map<std::string, nlohmann::json> all;
  for (auto& rec : read_record_lines(*smoke_ / "episodes.jsonl")) all[rec.at("key")] = rec;
  std::set<std::string> keys{"nonexistent"};
  for (const auto& [key, rec] : all) keys.insert(key);
  EXPECT_EQ(read_run_records(d, keys), all);
  EXPECT_EQ(read_run_records(*smoke_, keys), all);
  const auto two = read_run_records(d, {kKeys[0], kKeys[2]});
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two.at(kKeys[2]), all.at(kKeys[2]));
}

TEST_F(Replay, InputErrorsRunNothing) {
  const fs::path out = fresh_dir("errors_out");
  Result r = run({"replay", kSmoke, kKeys[0], "sparse/s9/e0/rappids", "--out", out.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "'sparse/s9/e0/rappids'")) << r.err;
  EXPECT_TRUE(contains(r.err, "sparse/s1/e0/rappids")) << r.err;  // a valid key listed
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run({"replay", kSmoke, "--out", out.string()}).code, 2);  // no keys
  EXPECT_EQ(run({"replay", kSmoke, kKeys[0], "--sample", "2", "--out", out.string()}).code, 2);
  EXPECT_EQ(run({"replay", kSmoke, "--sample", "13", "--out", out.string()}).code, 2);
  EXPECT_EQ(run({"replay", kSmoke, kKeys[0]}).code, 2);  // no --out
  EXPECT_EQ(run({"replay", kSmoke, kKeys[0], "--out", out.string(), "--compare", fresh_dir("none").string()}).code, 2);
  // A run directory lacking the key's record (a shard, say).
  const fs::path partial = copy_run(*smoke_, "partial", [](nlohmann::json& r) {
    if (r.at("key") == kKeys[0]) r["key"] = "elsewhere";
  });
  r = run({"replay", kSmoke, kKeys[0], "--out", out.string(), "--compare", partial.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, kKeys[0])) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Replay, ARunOfAnotherSuiteIsRefusedNamingTheDifference) {
  const fs::path d = fresh_dir("tiny");
  fs::create_directories(d);
  std::ofstream(d / "tiny.yaml") << kTinySuite;
  const fs::path tiny_run = d / "run";
  ASSERT_EQ(run({"run", (d / "tiny.yaml").string(), "--no-progress", "--out", tiny_run.string()}).code, 0);
  const fs::path out = fresh_dir("mismatch_out");
  const Result r = run({"replay", kSmoke, kKeys[0], "--out", out.string(), "--compare", tiny_run.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "different suite configuration")) << r.err;
  EXPECT_TRUE(contains(r.err, "first difference at suite/")) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReplayFrames, FramesAreAddedAndLeftOutOfTheComparisonWhenTheSuiteKeepsNone) {
  const fs::path d = fresh_dir("frames");
  fs::create_directories(d);
  const std::string suite = (d / "tiny.yaml").string();
  std::ofstream(suite) << kTinySuite;
  const fs::path tiny_run = d / "run";
  ASSERT_EQ(run({"run", suite, "--no-progress", "--out", tiny_run.string()}).code, 0);
  const std::string key = "sparse/s2/e0/paper";
  const std::string file = episode_file_stem(key) + ".json";

  Result r = run({"replay", suite, key, "--out", (d / "plain").string(), "--compare", tiny_run.string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(read_json(d / "plain" / file).at("episode").at("frames").empty());

  r = run({"replay", suite, key, "--frames", "--out", (d / "framed").string(), "--compare", tiny_run.string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "MATCH " + key)) << r.out;
  const nlohmann::json doc = read_json(d / "framed" / file);
  EXPECT_EQ(doc.at("replay").at("frames_compared"), false);
  EXPECT_EQ(doc.at("config").at("settings").at("record_frames"), true);
  // What scripts/plot_flight.py reads.
  const nlohmann::json& ep = doc.at("episode");
  ASSERT_FALSE(ep.at("frames").empty());
  for (const char* k : {"t_s", "p_WB_est", "v_WB_est", "p_WB_true", "planned", "candidates_sampled",
                        "candidates_better"})
    EXPECT_TRUE(ep.at("frames")[0].contains(k)) << k;
  EXPECT_TRUE(ep.contains("end") && ep.contains("end_time_s"));
  EXPECT_FALSE(doc.at("forest").at("cones").empty());
  EXPECT_EQ(doc.at("forest").at("cones")[0].size(), 8u);
  for (const char* k : {"spheres", "start", "goal"}) EXPECT_TRUE(doc.at("forest").contains(k)) << k;
  EXPECT_EQ(doc.at("variant").at("name"), "paper");
  EXPECT_TRUE(doc.at("variant").contains("v_max_mps"));
  EXPECT_EQ(doc.at("scene").at("family"), "sparse");
  EXPECT_EQ(doc.at("scene").at("seed"), 2);
  EXPECT_TRUE(doc.at("provenance").contains("command"));
  EXPECT_TRUE(fs::exists(d / "framed" / (episode_file_stem(key) + ".path_map.png")));
  // The framed replay's summary fields equal the recorded frameless record's.
  for (auto& rec : read_record_lines(tiny_run / "episodes.jsonl")) {
    if (rec.at("key") != key) continue;
    nlohmann::json a = deterministic_view(rec), b = deterministic_view(ep);
    a.erase("frames");
    b.erase("frames");
    EXPECT_EQ(a, b);
  }
}

TEST(ReplaySample, SampleFourOfSmokeThroughTheBinary) {
  const fs::path out = fresh_dir("sample");
  const Result r = run({"replay", kSmoke, "--sample", "4", "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  std::set<std::string> variants, sets, files;
  for (const auto& f : fs::directory_iterator(out)) {
    if (f.path().extension() != ".json") continue;
    const nlohmann::json doc = read_json(f.path());
    files.insert(doc.at("suite").at("key"));
    variants.insert(doc.at("episode").at("variant"));
    sets.insert(doc.at("episode").at("scene_set"));
  }
  EXPECT_EQ(files.size(), 4u);
  EXPECT_GT(variants.size(), 1u);
  EXPECT_GT(sets.size(), 1u);
}

// The sampling rule's promises, for every n, on suites of different shapes.
TEST(ReplaySample, EveryNGivesDistinctKeysInSuiteOrderCoveringVariants) {
  const std::vector<Suite> shapes{
      load_suite(kSmoke),
      parse_suite("suite: a\nscene_sets: [{name: x, seeds: 5}, {name: y, seeds: 1, episodes_per_scene: 2}]\n"
                  "variants: [rappids, paper, paper-goal-yaw]\n",
                  "a"),
      parse_suite("suite: b\nscene_sets: [{name: x, seeds: 1}]\nvariants: [rappids, paper]\n", "b"),
  };
  for (const Suite& suite : shapes) {
    const std::vector<SuiteEpisode> all = suite.episodes();
    std::map<std::string, std::size_t> order;
    for (std::size_t i = 0; i < all.size(); ++i) order[all[i].key] = i;
    for (std::size_t n = 1; n <= all.size(); ++n) {
      const std::vector<SuiteEpisode> s = sample_suite_episodes(suite, n);
      ASSERT_EQ(s.size(), n);
      std::set<std::size_t> variants, sets;
      for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) {
          EXPECT_LT(order.at(s[i - 1].key), order.at(s[i].key)) << suite.name << " n=" << n;
        }
        variants.insert(s[i].variant_index);
        sets.insert(s[i].scene_set_index);
      }
      EXPECT_EQ(variants.size(), std::min(n, suite.variants.size())) << suite.name << " n=" << n;
      if (n == all.size()) {
        EXPECT_EQ(sets.size(), suite.scene_sets.size());
      }
      EXPECT_EQ(sample_suite_episodes(suite, n)[0].key, s[0].key);  // deterministic
    }
    EXPECT_THROW(sample_suite_episodes(suite, 0), std::invalid_argument);
    EXPECT_THROW(sample_suite_episodes(suite, all.size() + 1), std::invalid_argument);
  }
  // Strata: the paper-like 4 x 45 x 14 shape spreads 6 samples over all four scene sets.
  const Suite paper = load_suite(std::string(RAPPIDS_TEST_SOURCE_DIR) + "/bench/suites/paper.yaml");
  std::set<std::size_t> sets;
  for (const auto& e : sample_suite_episodes(paper, 6)) sets.insert(e.scene_set_index);
  EXPECT_EQ(sets.size(), std::min<std::size_t>(4, paper.scene_sets.size()));
}

TEST(ReplayJsonDifference, LocatesTheFirstDifference) {
  using nlohmann::json;
  const json a = json::parse(R"({"a": 1, "b": {"c": [1, 2, 3], "d/e": "x"}, "z": 2.0})");
  EXPECT_FALSE(first_difference(a, a).has_value());
  json b = a;
  b["z"] = 2;  // numbers compare by value
  EXPECT_FALSE(first_difference(a, b).has_value());
  b["b"]["c"][1] = 5;
  b["z"] = 3;
  auto d = first_difference(a, b);  // keys in order: /b/c/1 comes before /z
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->path, "/b/c/1");
  EXPECT_EQ(*d->a, 2);
  EXPECT_EQ(*d->b, 5);
  b = a;
  b["b"]["c"].push_back(4);
  d = first_difference(a, b);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->path, "/b/c/3");
  EXPECT_FALSE(d->a.has_value());
  b = a;
  b["b"]["d/e"] = "y";
  EXPECT_EQ(first_difference(a, b)->path, "/b/d~1e");
  b = a;
  b.erase("a");
  d = first_difference(a, b);
  EXPECT_EQ(d->path, "/a");
  EXPECT_FALSE(d->b.has_value());
  EXPECT_EQ(first_difference(json(1), json("1"))->path, "");
  // The suite comparison ignores only the file path.
  json s1 = {{"suite", "x"}, {"source", "a.yaml"}, {"seed", 1}}, s2 = s1;
  s2["source"] = "/elsewhere/a.yaml";
  EXPECT_FALSE(suite_difference(s1, s2).has_value());
  s2["seed"] = 2;
  EXPECT_EQ(suite_difference(s1, s2)->path, "/seed");
}

// A recording made before end causes (schema v1) still checks a replay:
// the fields v2 added are left out of the comparison, everything else is
// compared (a real difference still shows).
TEST(ReplayCompare, ASchemaV1RecordingComparesOnWhatItHolds) {
  EpisodeRecord r;
  r.variant = "paper";
  r.scene_set = "s";
  r.end = EpisodeEnd::kTimeout;
  r.cause = EndCause::kStuck;
  r.timeout = TimeoutEvidence{10.0, 0.5, 0.2};
  r.path_length_m = 12.5;
  const nlohmann::json v2 = to_json(r);
  nlohmann::json v1 = v2;
  v1["schema"] = std::string(kEpisodeSchemaV1);
  v1.erase("cause");
  v1.erase("collision");
  v1.erase("timeout");
  auto [a, b] = comparable_views(v1, v2);
  EXPECT_EQ(a, b);
  v1["path_length_m"] = 12.75;
  std::tie(a, b) = comparable_views(v1, v2);
  EXPECT_NE(a, b);
  // Two v2 records compare their causes.
  nlohmann::json other = v2;
  other["cause"] = "loitering";
  std::tie(a, b) = comparable_views(v2, other);
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace rappids
