// `rappids-bench render`: runs the built executable (path from the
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

#include "scenes/depth_camera.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/png_io.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

std::string binary() {
  if (const char* dir = std::getenv("RAPPIDS_BINARY_DIR")) return std::string(dir) + "/bench/rappids-bench";
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : (self.parent_path() / "rappids-bench").string();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class CliRender : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(binary().empty()) << "cannot locate rappids-bench (set RAPPIDS_BINARY_DIR)";
    ASSERT_TRUE(fs::exists(binary())) << binary() << " is not built";
    dir_ = fs::temp_directory_path() / ("rappids_cli_render_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult run(const std::string& args) const {
    std::string cmd = "'";
    cmd.append(binary()).append("' render ").append(args);
    cmd.append(" > '").append((dir_ / "stdout.txt").string()).append("' 2> '");
    cmd.append((dir_ / "stderr.txt").string()).append("'");
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    return r;
  }

  fs::path dir_;
};

TEST_F(CliRender, HelpExitsZero) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* opt : {"--line", "--poses", "--noise", "--threads", "--out", "--family", "--seed"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST_F(CliRender, BadArgumentsFailWithAMessage) {
  const fs::path out = dir_ / "out";
  struct Case {
    std::string args, expect;
  };
  const fs::path bad_csv = dir_ / "bad.csv";
  { std::ofstream(bad_csv) << "x,y,z,yaw_rad\n1,0,1,0\n2,0,abc,0\n"; }
  // Issue 11: a first data line that fails to parse was taken for a header
  // (defect 10); a coordinate of 1e20 tripped an Embree assertion (defect 9).
  const fs::path bad_first = dir_ / "bad_first.csv", huge = dir_ / "huge.csv";
  { std::ofstream(bad_first) << "1,0,1x,0\n2,0,1,0\n"; }
  { std::ofstream(huge) << "1e20,0,1,0\n"; }
  for (const Case& c : std::vector<Case>{{"--noise loud", "--noise"},
                                         {"--threads 0", "--threads"},
                                         {"--line 0", "--line"},
                                         {"--density -1", "density"},
                                         {"--family huge", "huge"},
                                         {"--poses '" + (dir_ / "missing.csv").string() + "'", "missing.csv"},
                                         {"--poses '" + bad_csv.string() + "'", "line 3"},
                                         {"--line 2 --poses '" + bad_csv.string() + "'", "xcludes"},
                                         {"--poses '" + bad_first.string() + "'", "line 1"},
                                         {"--poses '" + huge.string() + "'", "out of range"},
                                         {"--line 1000000", "--line"},
                                         {"--no-such-option", "no-such-option"}}) {
    const RunResult r = run(c.args + " --out '" + out.string() + "'");
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_LT(r.exit_code, 128) << c.args << ": a crash, not an error";
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out / "render.json")) << c.args << ": nothing is written on bad input";
  }
}

TEST_F(CliRender, WritesDepthPngsMatchingTheLibraryAndJson) {
  const fs::path out = dir_ / "out";
  const RunResult r = run("--family dense --seed 4 --line 2 --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "render.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j.at("frames").size(), 2u);
  EXPECT_EQ(j.at("camera").at("width"), 640);
  EXPECT_EQ(j.at("camera").at("noise").at("kind"), "off");
  EXPECT_FALSE(j.at("provenance").at("git_commit").get<std::string>().empty());
  EXPECT_TRUE(j.at("provenance").contains("compiler_flags"));
  EXPECT_GT(j.at("timing").at("render_ms_median").get<double>(), 0.0);
  // Frame 1 is at the goal end of the line; re-render it with the library.
  const Forest forest = generate_forest(ForestSpec::preset("dense"), 4);
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  DepthCamera camera;
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& f = j.at("frames").at(i);
    const DepthImage png = read_png_gray16((out / f.at("file").get<std::string>()).string());
    EXPECT_TRUE(fs::exists(out / f.at("preview").get<std::string>()));
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d p = (i == 0 ? forest.mission.start : forest.mission.goal);
    X_WB.translation() = Eigen::Vector3d(p.x(), p.y(), forest.geometry.ground.height(p.x(), p.y()) + 1.0);
    EXPECT_NEAR(f.at("position").at(0).get<double>(), X_WB.translation().x(), 1e-9);
    const DepthImage expected = camera.render(scene, X_WB, 0);
    EXPECT_EQ(png.mm, expected.mm) << "frame " << i;
    EXPECT_EQ(f.at("returns").get<long>(), std::count_if(png.mm.begin(), png.mm.end(), [](auto v) { return v != 0; }));
  }
}

TEST_F(CliRender, PosesFromCsv) {
  const fs::path csv = dir_ / "poses.csv";
  { std::ofstream(csv) << "# x,y,z,yaw_rad\n5,0,1.2,0.3\n\n6,1,1.0,-0.2\n7,-1,1.5,0\n"; }
  const fs::path out = dir_ / "out";
  const RunResult r =
      run("--poses '" + csv.string() + "' --noise stereo --threads 2 --no-preview --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "render.json"));
  ASSERT_EQ(j.at("frames").size(), 3u);
  EXPECT_DOUBLE_EQ(j.at("frames").at(0).at("yaw_rad").get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j.at("frames").at(2).at("position").at(2).get<double>(), 1.5);
  EXPECT_EQ(j.at("camera").at("noise").at("kind"), "stereo");
  EXPECT_TRUE(fs::exists(out / "depth_0002.png"));
  EXPECT_FALSE(fs::exists(out / "depth_0000_preview.png"));
}

}  // namespace
}  // namespace rappids
