// `rappids-bench scene`: runs the built executable (path from the
// RAPPIDS_BINARY_DIR environment variable that CTest sets).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string err;
};

// $RAPPIDS_BINARY_DIR/bench/rappids-bench; if the variable is unset, the
// rappids-bench beside this test executable (both live in <build>/bench).
std::string binary() {
  if (const char* dir = std::getenv("RAPPIDS_BINARY_DIR")) return std::string(dir) + "/bench/rappids-bench";
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : (self.parent_path() / "rappids-bench").string();
}

class CliScene : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(binary().empty()) << "cannot locate rappids-bench (set RAPPIDS_BINARY_DIR)";
    ASSERT_TRUE(fs::exists(binary())) << binary() << " is not built";
    dir_ = fs::temp_directory_path() / ("rappids_cli_scene_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult run(const std::string& args) const {
    const fs::path err = dir_ / "stderr.txt";
    std::string cmd = "'";  // built by appending: GCC 12 warns falsely (-Wrestrict) on a chain of operator+
    cmd.append(binary()).append("' scene ").append(args);
    cmd.append(" > '").append((dir_ / "stdout.txt").string()).append("' 2> '").append(err.string()).append("'");
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
  }

  fs::path dir_;
};

TEST_F(CliScene, WritesObjMapAndJson) {
  const fs::path out = dir_ / "out";
  const RunResult r = run("--family dense --seed 2 --rough-ground --bushes --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(out / "scene.obj"), 1000u);
  EXPECT_GT(fs::file_size(out / "map.png"), 100u);
  std::ifstream in(out / "scene.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("seed"), 2);
  EXPECT_EQ(j.at("family"), "dense");
  EXPECT_EQ(j.at("spec").at("density"), 0.2);
  EXPECT_EQ(j.at("spec").at("rough_ground"), true);
  EXPECT_GT(j.at("spec").at("bush_density").get<double>(), 0.0);
  // The recorded scene is the one the library generates from the recorded spec.
  ForestSpec spec = ForestSpec::preset("dense");
  spec.rough_ground = true;
  spec.bush_density = j.at("spec").at("bush_density").get<double>();
  const Forest f = generate_forest(spec, 2);
  EXPECT_EQ(j.at("scene").at("tree_count"), f.trees.size());
  EXPECT_EQ(j.at("scene").at("bush_count"), f.geometry.spheres.size());
  for (const char* key : {"git_commit", "compiler", "compiler_flags", "host", "time_utc"})
    EXPECT_FALSE(j.at("provenance").at(key).get<std::string>().empty()) << key;
}

TEST_F(CliScene, DensityOverrideAndNoObj) {
  const fs::path out = dir_ / "out";
  const RunResult r = run("--density 0.3 --no-obj --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "scene.obj"));
  EXPECT_TRUE(fs::exists(out / "map.png"));
  std::ifstream in(out / "scene.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("spec").at("density"), 0.3);
  EXPECT_EQ(j.at("family"), "medium");
  EXPECT_EQ(j.at("seed"), 1);
}

TEST_F(CliScene, NegativeDensityFailsNamingTheField) {
  const fs::path out = dir_ / "bad";
  const RunResult r = run("--density -1 --out '" + out.string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("density"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));  // nothing written
}

TEST_F(CliScene, BadFamilyAndBadSeedFail) {
  RunResult r = run("--family jungle --out '" + (dir_ / "x").string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("jungle"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sparse"), std::string::npos) << r.err;
  for (const char* seed : {"abc", "-1"}) {
    r = run(std::string("--seed ") + seed + " --out '" + (dir_ / "x").string() + "'");
    EXPECT_NE(r.exit_code, 0) << seed;
    EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

}  // namespace
}  // namespace rappids
