// `rappids-bench gallery`: on a small run it writes the index, one document
// and one depth image per chosen failure, each replay equal to its record and
// consistent with the record's collision evidence; bad input exits 2 with a
// message naming the problem, before anything is written.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/test/rappids_bench_process.hpp"
#include "scenes/png_io.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return test_process::fresh_dir("gallery", name); }

test_process::Captured run(const std::vector<std::string>& args) {
  static int calls = 0;
  return test_process::run_captured(args, fresh_dir("logs_" + std::to_string(calls++)));
}

// A run with failures of two causes (measured on integration b4f9f14: the
// original planner ends stuck on 4 of the 5 seeds and in an outside-fov
// collision on seed 4; paper reaches the goal on all; the set name seeds
// the episodes, so it stays "dense"). Records are
// deterministic, so this changes only when flights do.
const fs::path& small_run() {
  static const fs::path* dir = nullptr;
  if (dir) return *dir;
  const fs::path d = fresh_dir("run");
  fs::create_directories(d);
  const fs::path suite = d.parent_path() / "gallery_suite.yaml";
  std::ofstream(suite) << "suite: gallery-test\nseed: 7\n"
                          "scene_sets:\n  - {name: dense, density: 0.1, seeds: 5, spec: {length: 25}}\n"
                          "variants: [rappids, paper]\n"
                          "episode:\n  time_limit_s: 25\n  goal_distance: 20\n  camera_rate_hz: 30\n"
                          "  camera: {noise: stereo, width: 320, height: 240, fx: 193, fy: 193, cx: 160, cy: 120}\n"
                          "  record_frames: false\n"
                          "planner:\n  candidates: 1000\n";
  const auto r = run({"run", suite.string(), "--out", d.string(), "--threads", "2"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  dir = new fs::path(d);
  return *dir;
}

std::vector<nlohmann::json> read_records(const fs::path& run_dir) {
  std::ifstream in(run_dir / "episodes.jsonl");
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(CliGallery, WritesTheChosenFailuresWithTheirFramesAndReplaysThemExactly) {
  const fs::path& run_dir = small_run();
  const fs::path out = fresh_dir("gallery");
  const auto r = run({"gallery", run_dir.string(), "--out", out.string(), "--per-cause", "1", "--threads", "2"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;

  // The cells: every (variant, end, cause) of the failures, with its count.
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> want;
  std::map<std::string, nlohmann::json> by_key;
  for (const auto& rec : read_records(run_dir)) {
    by_key[rec["key"]] = rec;
    if (rec["end"] != "reached" && rec["end"] != "error") ++want[{rec["variant"], rec["end"], rec["cause"]}];
  }
  ASSERT_FALSE(want.empty()) << "the small run has no failure to show";
  std::ifstream in(out / "gallery.json");
  const nlohmann::json index = nlohmann::json::parse(in);
  EXPECT_EQ(index["per_cause"], 1);
  ASSERT_EQ(index["cells"].size(), want.size());
  std::set<std::string> shown;
  for (const auto& c : index["cells"]) {
    const auto k = std::make_tuple(c["variant"].get<std::string>(), c["end"].get<std::string>(),
                                   c["cause"].get<std::string>());
    ASSERT_TRUE(want.count(k)) << c.dump();
    EXPECT_EQ(c["count"].get<std::size_t>(), want[k]);
    ASSERT_EQ(c["keys"].size(), 1u);
    const std::string key = c["keys"][0];
    EXPECT_EQ(by_key.at(key)["cause"], c["cause"]);
    shown.insert(key);
  }
  ASSERT_EQ(index["episodes"].size(), shown.size());
  int collisions_with_frames = 0;
  for (const auto& e : index["episodes"]) {
    ASSERT_TRUE(shown.count(e["key"])) << e.dump();
    std::ifstream f(out / e["file"].get<std::string>());
    ASSERT_TRUE(f) << e["file"];
    const nlohmann::json doc = nlohmann::json::parse(f);
    const nlohmann::json& rec = by_key.at(e["key"]);
    EXPECT_TRUE(doc["replay"]["match"].get<bool>()) << doc["replay"].dump();
    EXPECT_EQ(doc["cause"], rec["cause"]);
    EXPECT_GT(doc["path_W"].size(), 2u);
    // The path ends when the episode did.
    EXPECT_NEAR(doc["path_W"].back()[0].get<double>(), rec["end_time_s"].get<double>(), 0.011) << e["key"];
    ASSERT_FALSE(doc["frame"].is_null()) << e["key"];
    const nlohmann::json& fr = doc["frame"];
    const DepthImage img = read_png_gray16((out / fr["depth_png"].get<std::string>()).string());
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 240);
    if (rec["end"] != "collision" || rec["collision"]["frame"].is_null()) continue;
    // The frame shown is the one the classifier judged the contact in, and the
    // contact projects where the record says.
    const nlohmann::json& c = rec["collision"];
    EXPECT_TRUE(fr["certified"].get<bool>());
    EXPECT_EQ(fr["index"], c["frame"]);
    EXPECT_EQ(doc["tracked"]["frame"], c["frame"]);
    ASSERT_FALSE(doc["contact"].is_null());
    for (int i = 0; i < 3; ++i)
      EXPECT_DOUBLE_EQ(doc["contact"]["surface_W"][i].get<double>(), c["contact_W"][i].get<double>());
    EXPECT_NEAR(fr["contact_px"]["z"].get<double>(), c["depth_m"].get<double>(), 1e-9);
    if (c["pixel"][0].is_number()) {
      EXPECT_NEAR(fr["contact_px"]["u"].get<double>(), c["pixel"][0].get<double>(), 1e-6);
      EXPECT_NEAR(fr["contact_px"]["v"].get<double>(), c["pixel"][1].get<double>(), 1e-6);
      EXPECT_NEAR(fr["contact_px"]["outside_px"].get<double>(), c["outside_px"].get<double>(), 1e-6);
    }
    // The projected plan starts at the camera (depth ~0) and the tracked
    // trajectory starts at the plan's time.
    ASSERT_GT(fr["trajectory_px"].size(), 2u);
    EXPECT_NEAR(fr["trajectory_px"][0][3].get<double>(), 0.0, 0.1);
    EXPECT_DOUBLE_EQ(doc["tracked"]["t0_s"].get<double>(), fr["t_s"].get<double>());
    ++collisions_with_frames;
  }
  EXPECT_GT(collisions_with_frames, 0) << "no collision with a certifying frame was shown";
}

TEST(CliGallery, RefusesBadInputWithExitTwoAndWritesNothing) {
  const fs::path out = fresh_dir("refused");
  const auto missing = run({"gallery", fresh_dir("no_such_run").string(), "--out", out.string()});
  EXPECT_EQ(missing.code, 2) << missing.err;
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;

  const fs::path& run_dir = small_run();
  for (const std::string k : {"0", "-2"}) {
    const auto bad = run({"gallery", run_dir.string(), "--out", out.string(), "--per-cause", k});
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_NE(bad.err.find("--per-cause must be >= 1, got " + k), std::string::npos) << bad.err;
  }
  const fs::path empty = fresh_dir("empty_run");
  fs::create_directories(empty);
  const auto no_run = run({"gallery", empty.string(), "--out", out.string()});
  EXPECT_EQ(no_run.code, 2) << no_run.err;
  EXPECT_NE(no_run.err.find("run.json"), std::string::npos) << no_run.err;
  const auto no_suite = run({"gallery", run_dir.string(), "--out", out.string(), "--suite", "/nonexistent.yaml"});
  EXPECT_EQ(no_suite.code, 2) << no_suite.err;
  EXPECT_NE(no_suite.err.find("/nonexistent.yaml"), std::string::npos) << no_suite.err;
  EXPECT_FALSE(fs::exists(out)) << "a refused gallery wrote " << out;
}

}  // namespace
}  // namespace rappids
