// Mesh scenes everywhere a forest works, through the binary: `scene`,
// `render` and `fly` take a suite's scene set (--suite FILE --set NAME
// --seed N: forest or mesh, Suite::scene), `fly` flies the suite's episode
// as `run` does, `difficulty` measures a mesh set's own scene (SUITE and
// RUN_DIR forms, equal bytes), `report` adds the difficulty tables once
// scenes.jsonl is there, and `gallery` writes a mesh scene's triangles.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/suite.hpp"
#include "bench/harness/suite_episode.hpp"
#include "bench/harness/suite_run.hpp"
#include "bench/test/rappids_bench_process.hpp"
#include "metrics/difficulty/scene_difficulty.hpp"
#include "metrics/records.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec_json.hpp"
#include "scenes/ground_truth.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;
using test_process::fresh_dir;
using test_process::read_text;
using test_process::run_captured;
using test_process::shipped_suite;

const std::string kYard = std::string(RAPPIDS_TEST_SOURCE_DIR) + "/bench/suites/meshes/yard.obj";

/// A small suite: the yard (one mission) and two short sparse forests, `paper`, 3 s, 160x120.
fs::path write_tiny_suite(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path p = dir / "tiny.yaml";
  std::ofstream(p) << "suite: tiny\nseed: 1\nscene_sets:\n"
                      "  - name: yard\n    mesh:\n      path: " << kYard << "\n      unit_m: 0.01\n      up: y\n"
                      "      missions:\n        - {start: [0, 0, 1.5], goal: [30, 0, 1.5]}\n"
                      "  - name: sparse\n    family: sparse\n    spec: {length: 20, goal_distance: 15}\n    seeds: 2\n"
                      "variants: [paper]\n"
                      "episode:\n  time_limit_s: 3\n"
                      "  camera: {width: 160, height: 120, fx: 96.5, fy: 96.5, cx: 80, cy: 60}\n"
                      "planner:\n  candidates: 300\n";
  return p;
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_text(p)); }

std::size_t count_lines_starting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) n += l.rfind(prefix, 0) == 0;
  return n;
}

TEST(CliMeshScenes, SceneTakesASuitesMeshOrForestSet) {
  const fs::path dir = fresh_dir("cli_mesh", "scene");
  const fs::path out = dir / "yard";
  auto r = run_captured({"scene", "--suite", shipped_suite("mesh"), "--seed", "2", "--out", out.string()}, dir / "l1");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = read_json(out / "scene.json");
  EXPECT_EQ(j.at("family"), "mesh");
  EXPECT_EQ(j.at("scene_set"), "yard");
  EXPECT_EQ(j.at("seed"), 2);
  EXPECT_EQ(j.at("suite").at("name"), "mesh");
  EXPECT_EQ(j.at("mesh").at("missions").size(), 2u);
  EXPECT_FALSE(j.contains("spec"));
  // Seed 2 is the second mission (mesh_scene.hpp: files x missions).
  EXPECT_EQ(j.at("scene").at("start"), nlohmann::json::array({0.0, 4.0, 1.5}));
  EXPECT_EQ(j.at("scene").at("mesh_triangle_count"), 180);
  const std::string obj = read_text(out / "scene.obj");
  EXPECT_EQ(count_lines_starting(obj, "o mesh"), 1u);
  EXPECT_EQ(count_lines_starting(obj, "f "), 180u + 2u);  // the mesh and the flat ground
  EXPECT_GT(fs::file_size(out / "map.png"), 100u);

  // A forest set of a suite: the set's spec and seed.
  const fs::path suite = write_tiny_suite(dir / "suite");
  const fs::path forest = dir / "forest";
  r = run_captured({"scene", "--suite", suite.string(), "--set", "sparse", "--seed", "2", "--out", forest.string()},
                   dir / "l2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json f = read_json(forest / "scene.json");
  const Suite s = load_suite(suite.string());
  EXPECT_EQ(f.at("family"), "sparse");
  EXPECT_EQ(f.at("scene_set"), "sparse");
  EXPECT_EQ(f.at("spec"), forest_spec_to_json(s.scene_sets[1].spec));
  EXPECT_EQ(f.at("scene").at("tree_count"), generate_forest(s.scene_sets[1].spec, 2).trees.size());
}

TEST(CliMeshScenes, SelectionErrorsNameTheProblemAndWriteNothing) {
  const fs::path dir = fresh_dir("cli_mesh", "errors");
  const fs::path suite = write_tiny_suite(dir / "suite");
  const fs::path out = dir / "out";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"scene", "--suite", shipped_suite("mesh"), "--family", "dense"}, "--family"},
      {{"scene", "--suite", shipped_suite("mesh"), "--bushes"}, "--bushes"},
      {{"scene", "--set", "yard"}, "give --suite FILE too"},
      {{"scene", "--suite", shipped_suite("mesh"), "--set", "yrad"}, "no scene set 'yrad' (it has yard)"},
      {{"scene", "--suite", shipped_suite("mesh"), "--seed", "3"}, "has no scene seed 3"},
      {{"scene", "--suite", suite.string()}, "has 2 scene sets: choose one with --set (yard, sparse)"},
      {{"render", "--suite", suite.string(), "--set", "nope"}, "no scene set 'nope'"},
      {{"fly", "--episode", "1"}, "--episode numbers a suite's episodes"},
      {{"fly", "--suite", suite.string(), "--set", "yard", "--episode", "1"}, "has 1 episode(s) per scene"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::vector<std::string> args = cases[i].first;
    args.insert(args.end(), {"--out", out.string()});
    std::string log = "l";  // appended: GCC 12 warns falsely (-Wrestrict) on "l" + std::to_string(i)
    log.append(std::to_string(i));
    const auto r = run_captured(args, dir / log);
    EXPECT_NE(r.code, 0) << i;
    EXPECT_NE(r.err.find(cases[i].second), std::string::npos) << i << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << i;
  }
}

TEST(CliMeshScenes, FlyFliesTheSuitesEpisodeAsRunDoes) {
  const fs::path dir = fresh_dir("cli_mesh", "fly");
  const fs::path suite_file = write_tiny_suite(dir / "suite");
  const fs::path out = dir / "out";
  const auto r = run_captured({"fly", "--suite", suite_file.string(), "--set", "yard", "--out", out.string()}, dir / "l");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = read_json(out / "episode.json");
  EXPECT_EQ(j.at("scene").at("family"), "mesh");
  EXPECT_EQ(j.at("suite").at("key"), "yard/s1/e0/paper");
  EXPECT_EQ(j.at("forest").at("mesh").at("triangles").size(), 180u);
  EXPECT_GT(fs::file_size(out / "path_map.png"), 100u);
  // The record is the one `run` flies for that key (run_suite_episode, frames kept).
  const Suite suite = load_suite(suite_file.string());
  const SuiteEpisode e = suite.episodes().at(0);
  ASSERT_EQ(e.key, "yard/s1/e0/paper");
  const EpisodeOutput o = run_suite_episode(suite, e, make_builtin_strategy_registry(), true);
  const nlohmann::json expected = nlohmann::json::parse(to_json(o.record).dump());
  EXPECT_GT(j.at("episode").at("frames").size(), 10u);
  EXPECT_EQ(deterministic_view(j.at("episode")), deterministic_view(expected));
}

TEST(CliMeshScenes, DifficultyReportAndGalleryOfAMeshAndForestRun) {
  const fs::path dir = fresh_dir("cli_mesh", "run");
  const fs::path suite_file = write_tiny_suite(dir / "suite");
  const fs::path run = dir / "run";
  auto r = run_captured({"run", suite_file.string(), "--out", run.string(), "--threads", "2"}, dir / "l_run");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string plain_tables = read_text(run / "tables.md");
  EXPECT_EQ(plain_tables.find("Scene difficulty"), std::string::npos);

  // difficulty RUN_DIR: RUN_DIR/scenes.jsonl, the same bytes as the SUITE form.
  r = run_captured({"difficulty", run.string(), "--threads", "2"}, dir / "l_d1");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_captured({"difficulty", suite_file.string(), "--out", (dir / "suite.jsonl").string(), "--threads", "1"},
                   dir / "l_d2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = read_text(run / "scenes.jsonl");
  EXPECT_EQ(text, read_text(dir / "suite.jsonl"));
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].at("scene_set"), "yard");
  EXPECT_TRUE(lines[0].at("density").is_null());
  EXPECT_EQ(lines[1].at("density"), 0.05);
  // The yard's metrics are those of the mesh scene itself (not of a forest).
  const Suite suite = load_suite(suite_file.string());
  const Forest yard = suite.scene(0, 1);
  ASSERT_EQ(yard.geometry.mesh.triangles.size(), 180u);
  DifficultyConfig cfg;
  cfg.view.tan_half_h = 80.0 / 96.5;
  cfg.view.tan_half_v = 60.0 / 96.5;
  EXPECT_EQ(lines[0].at("config"), difficulty_config_json(cfg));
  const GroundTruth truth{yard.geometry};
  EXPECT_EQ(lines[0].at("metrics"), difficulty_json(scene_difficulty(truth, yard.mission, cfg)));
  EXPECT_EQ(lines[0].at("metrics").at("straight_min_clearance"), 0.0);  // the pillar at (17.2, -0.1) is on the line
  // A run directory whose suite file resolves differently is refused.
  const fs::path other = dir / "other.yaml";
  std::ofstream(other) << read_text(suite_file).replace(read_text(suite_file).find("seeds: 2"), 8, "seeds: 3");
  r = run_captured({"difficulty", run.string(), "--suite", other.string(), "--out", (dir / "x.jsonl").string()},
                   dir / "l_d3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does not resolve to the suite of"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.jsonl"));

  // report: the same tables, then the difficulty tables.
  r = run_captured({"report", run.string()}, dir / "l_report");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string tables = read_text(run / "tables.md");
  const auto body = [](const std::string& t) { return t.substr(t.find("-->")); };  // after the provenance
  ASSERT_NE(tables.find("### Scene difficulty by scene set"), std::string::npos) << tables;
  EXPECT_EQ(body(tables).substr(0, body(plain_tables).size()), body(plain_tables));
  EXPECT_NE(tables.find("| yard | 1 |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("### Success by difficulty tercile of view_best_depth"), std::string::npos);
  EXPECT_NE(read_text(run / "tables.tex").find("Spearman $\\rho$"), std::string::npos);

  // gallery: every episode timed out at 3 s; the yard's document carries its triangles.
  const fs::path gallery = dir / "gallery";
  r = run_captured({"gallery", run.string(), "--out", gallery.string(), "--per-cause", "3"}, dir / "l_gallery");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json doc = read_json(gallery / "yard__s1__e0__paper.json");
  EXPECT_TRUE(doc.at("density").is_null());
  EXPECT_EQ(doc.at("forest").at("mesh").at("triangles").size(), 180u);
  EXPECT_EQ(doc.at("forest").at("mesh").at("vertices").size(), yard.geometry.mesh.vertices.size());
  EXPECT_EQ(doc.at("replay").at("match"), true);
  EXPECT_FALSE(read_json(gallery / "sparse__s1__e0__paper.json").at("forest").contains("mesh"));
}

}  // namespace
}  // namespace rappids
