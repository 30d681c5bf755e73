// The resolved configuration every shipped suite writes into run.json
// (Suite::to_json(): each scene set's base_config, the variants) is byte for
// byte what it was when the fixtures in fixtures/resolved_configs/ were
// written, and so is that of fixtures/every_key.yaml, which sets every
// episode, camera, battery and planner key. The fixtures were written by
// the code before the config structs described their fields in tables
// (scenes/fields.hpp, issue 17); a deliberate change of the output rewrites
// them: RAPPIDS_WRITE_RESOLVED_CONFIGS=1 ./test_resolved_configs, then the
// diff goes into the commit that makes the change.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/harness/suite.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = RAPPIDS_TEST_SOURCE_DIR;
const fs::path kFixtures = kSource / "bench" / "test" / "fixtures" / "resolved_configs";

/// Every shipped suite and the every-key fixture.
std::vector<fs::path> suites() {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(kSource / "bench" / "suites"))
    if (entry.path().extension() == ".yaml") out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  out.push_back(kSource / "bench" / "test" / "fixtures" / "every_key.yaml");
  return out;
}

/// Suite::to_json() without "source" (an absolute path here, which differs between checkouts).
std::string resolved(const fs::path& suite) {
  nlohmann::json j = load_suite(suite.string()).to_json();
  j.erase("source");
  return j.dump(1);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// "" if a == b, else the first line where they differ, from each.
std::string first_difference(const std::string& a, const std::string& b) {
  if (a == b) return "";
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(sa, la)), more_b = static_cast<bool>(std::getline(sb, lb));
    if (!more_a && !more_b) return "(the same lines, other bytes)";
    if (!more_a || !more_b || la != lb)
      return "line " + std::to_string(line) + ": now '" + (more_a ? la : "<end>") + "', fixture '" +
             (more_b ? lb : "<end>") + "'";
  }
}

TEST(ResolvedConfigs, EveryShippedSuiteWritesTheBytesOfItsFixture) {
  const bool write = std::getenv("RAPPIDS_WRITE_RESOLVED_CONFIGS") != nullptr;
  const std::vector<fs::path> all = suites();
  ASSERT_GE(all.size(), 10u);
  for (const fs::path& suite : all) {
    const fs::path fixture = kFixtures / (suite.stem().string() + ".json");
    const std::string now = resolved(suite) + "\n";
    if (write) std::ofstream(fixture, std::ios::binary) << now;
    ASSERT_TRUE(fs::exists(fixture)) << fixture;
    EXPECT_EQ(first_difference(now, read_text(fixture)), "") << suite << " resolves to other bytes than " << fixture;
  }
}

// The fixtures hold what the suites say (not, say, every default).
TEST(ResolvedConfigs, TheEveryKeyFixtureHoldsItsValues) {
  const nlohmann::json j = nlohmann::json::parse(read_text(kFixtures / "every_key.json"));
  const nlohmann::json& plain = j.at("scene_sets").at(0).at("base_config");
  EXPECT_EQ(plain.at("settings").at("min_tail_time_s"), 0.15);
  EXPECT_EQ(plain.at("settings").at("planner_latency"), "measured");
  EXPECT_EQ(plain.at("camera").at("noise"), "stereo");
  EXPECT_EQ(plain.at("vehicle").at("battery_capacity_Ah"), 2.5);
  EXPECT_EQ(plain.at("planner").at("collision").at("no_return"), "occupied-at-min-range");
  EXPECT_EQ(plain.at("planner").at("collision").at("fov_clearance"), 0.1);  // written since it is set
  EXPECT_EQ(plain.at("planner").at("budget").at("max_candidates"), 500);
  EXPECT_EQ(plain.at("planner").at("input_limits").at("max_tilt"), 0.6);
  const nlohmann::json& overridden = j.at("scene_sets").at(1).at("base_config");
  EXPECT_EQ(overridden.at("camera").at("fx"), 95.0);  // width 320 -> 160 halves fx
  EXPECT_EQ(overridden.at("vehicle").at("control_dt_s"), 0.02);
  EXPECT_EQ(overridden.at("planner").at("budget").at("max_candidates"), -1);
}

}  // namespace
}  // namespace rappids
