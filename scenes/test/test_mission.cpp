// Mission::validate names the bad field; a forest's mission is its spec's.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec.hpp"
#include "scenes/mission.hpp"

namespace rappids {
namespace {

void expect_invalid(const Mission& m, const std::string& field) {
  try {
    m.validate();
    FAIL() << "expected an error naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Mission, ValidateNamesTheBadField) {
  Mission m;
  EXPECT_NO_THROW(m.validate());
  Mission bad = m;
  bad.start.x() = NAN;
  expect_invalid(bad, "Mission.start");
  bad = m;
  bad.goal.z() = INFINITY;
  expect_invalid(bad, "Mission.goal");
  bad = m;
  bad.area_max.y() = bad.area_min.y();
  expect_invalid(bad, "Mission.area");
}

TEST(Mission, MessagesGiveFieldRequirementAndShortestValue) {
  Mission bad;
  bad.goal.z() = INFINITY;
  std::string what;
  try {
    bad.validate();
  } catch (const std::invalid_argument& e) {
    what = e.what();
  }
  EXPECT_EQ(what, "Mission.goal[2] must be finite, got inf");
  bad = Mission{};
  bad.area_max.y() = -0.25;
  try {
    bad.validate();
  } catch (const std::invalid_argument& e) {
    what = e.what();
  }
  EXPECT_EQ(what, "Mission.area_max[1] must be finite and > area_min[1] (0), got -0.25");
}

TEST(Mission, AForestsMissionFollowsItsSpec) {
  ForestSpec spec = ForestSpec::preset("medium");
  spec.rough_ground = true;
  const Forest f = generate_forest(spec, 4);
  EXPECT_NO_THROW(f.mission.validate());
  EXPECT_EQ(f.mission.area_min, Eigen::Vector2d(0.0, -0.5 * spec.width));
  EXPECT_EQ(f.mission.area_max, Eigen::Vector2d(spec.length, 0.5 * spec.width));
  EXPECT_EQ(f.mission.goal.x(), spec.goal_distance);
  // The mission measures altitude from the scene's own ground.
  EXPECT_EQ(f.mission.ground.heights, f.geometry.ground.heights);
  EXPECT_DOUBLE_EQ(f.mission.start.z(), f.geometry.ground.height(0.0, 0.0) + spec.flight_height);
  EXPECT_DOUBLE_EQ(f.mission.goal.z(), f.geometry.ground.height(spec.goal_distance, 0.0) + spec.flight_height);
}

}  // namespace
}  // namespace rappids
