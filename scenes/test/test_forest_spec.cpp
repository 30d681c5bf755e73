// ForestSpec: validation names the bad field, presets, JSON round trip.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/forest_spec.hpp"
#include "scenes/forest_spec_json.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadCase {
  std::string field;  // expected in the message as "ForestSpec.<field>"
  std::function<void(ForestSpec&)> mutate;
};

std::vector<BadCase> bad_cases() {
  return {
      {"length", [](ForestSpec& s) { s.length = 0.0; }},
      {"length", [](ForestSpec& s) { s.length = kNaN; }},
      {"width", [](ForestSpec& s) { s.width = -1.0; }},
      {"width", [](ForestSpec& s) { s.width = kInf; }},
      {"density", [](ForestSpec& s) { s.density = -0.1; }},
      {"density", [](ForestSpec& s) { s.density = kNaN; }},
      {"density", [](ForestSpec& s) { s.density = 1e5; }},  // 8e7 expected trees
      {"trunk_radius.min", [](ForestSpec& s) { s.trunk_radius = {0.0, 0.2}; }},
      {"trunk_radius.min", [](ForestSpec& s) { s.trunk_radius = {0.3, 0.2}; }},
      {"trunk_radius.max", [](ForestSpec& s) { s.trunk_radius.max = kNaN; }},
      {"trunk_height.min", [](ForestSpec& s) { s.trunk_height.min = -1.0; }},
      {"taper.max", [](ForestSpec& s) { s.taper = {0.5, 1.5}; }},
      {"taper.min", [](ForestSpec& s) { s.taper = {0.0, 0.5}; }},
      {"max_lean", [](ForestSpec& s) { s.max_lean = -0.1; }},
      {"max_lean", [](ForestSpec& s) { s.max_lean = 2.0; }},
      {"trunk_sink", [](ForestSpec& s) { s.trunk_sink = kNaN; }},
      {"branch_count.min", [](ForestSpec& s) { s.branch_count = {-1, 3}; }},
      {"branch_count.min", [](ForestSpec& s) { s.branch_count = {4, 3}; }},
      {"branch_count.max", [](ForestSpec& s) { s.branch_count = {0, 5000}; }},
      {"branch_length.min", [](ForestSpec& s) { s.branch_length.min = 0.0; }},
      {"branch_radius.min", [](ForestSpec& s) { s.branch_radius = {0.1, 0.05}; }},
      {"branch_taper.max", [](ForestSpec& s) { s.branch_taper.max = 1.01; }},
      {"branch_height.min", [](ForestSpec& s) { s.branch_height.min = -0.5; }},
      {"branch_elevation.max", [](ForestSpec& s) { s.branch_elevation.max = 2.0; }},
      {"branch_elevation.min", [](ForestSpec& s) { s.branch_elevation.min = -2.0; }},
      {"bush_density", [](ForestSpec& s) { s.bush_density = -1.0; }},
      {"bush_radius.min", [](ForestSpec& s) { s.bush_radius.min = -0.3; }},
      {"bush_lift", [](ForestSpec& s) { s.bush_lift = 1.5; }},
      {"ground_roughness", [](ForestSpec& s) { s.ground_roughness = -0.1; }},
      {"ground_wavelength.min", [](ForestSpec& s) { s.ground_wavelength = {0.0, 1.0}; }},
      {"ground_cell", [](ForestSpec& s) { s.ground_cell = 0.0; }},
      {"ground_cell", [](ForestSpec& s) { s.rough_ground = true; s.ground_cell = 1e-4; }},
      {"ground_margin", [](ForestSpec& s) { s.ground_margin = -1.0; }},
      {"clearing_radius", [](ForestSpec& s) { s.clearing_radius = -2.0; }},
      {"flight_height", [](ForestSpec& s) { s.flight_height = kNaN; }},
      {"goal_distance", [](ForestSpec& s) { s.goal_distance = 0.0; }},
      {"goal_distance", [](ForestSpec& s) { s.goal_distance = 50.0; }},  // beyond length 40
  };
}

TEST(ForestSpec, DefaultsAreValidAndDocumentedValues) {
  const ForestSpec s;
  EXPECT_NO_THROW(s.validate());
  EXPECT_DOUBLE_EQ(s.length, 40.0);
  EXPECT_DOUBLE_EQ(s.width, 20.0);
  EXPECT_DOUBLE_EQ(s.density, 0.1);
  EXPECT_DOUBLE_EQ(s.clearing_radius, 2.0);
  EXPECT_DOUBLE_EQ(s.goal_distance, 30.0);
  EXPECT_FALSE(s.rough_ground);
  EXPECT_EQ(s.bush_density, 0.0);
}

TEST(ForestSpec, EachInvalidFieldIsNamed) {
  for (const auto& c : bad_cases()) {
    ForestSpec s;
    c.mutate(s);
    try {
      s.validate();
      ADD_FAILURE() << "no exception for " << c.field;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("ForestSpec." + c.field + " ", 0), 0u) << "field " << c.field << ": " << msg;
      EXPECT_NE(msg.find(", got "), std::string::npos) << msg;  // scenes/check.hpp's format
    }
  }
}

TEST(ForestSpec, Presets) {
  EXPECT_DOUBLE_EQ(ForestSpec::preset("sparse").density, 0.05);
  EXPECT_DOUBLE_EQ(ForestSpec::preset("medium").density, 0.1);
  EXPECT_DOUBLE_EQ(ForestSpec::preset("dense").density, 0.2);
  for (const auto& n : ForestSpec::preset_names()) EXPECT_NO_THROW(ForestSpec::preset(n).validate());
  try {
    ForestSpec::preset("jungle");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("jungle"), std::string::npos);
    for (const auto& n : ForestSpec::preset_names()) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

TEST(ForestSpecJson, RoundTripKeepsEveryField) {
  ForestSpec s;
  s.length = 55.5;
  s.density = 0.123;
  s.trunk_radius = {0.11, 0.31};
  s.branch_count = {2, 9};
  s.rough_ground = true;
  s.bush_density = 0.07;
  s.goal_distance = 44.0;
  const nlohmann::json j = forest_spec_to_json(s);
  const ForestSpec r = forest_spec_from_json(j);
  EXPECT_EQ(forest_spec_to_json(r), j);
  EXPECT_EQ(r.length, 55.5);
  EXPECT_EQ(r.trunk_radius.max, 0.31);
  EXPECT_EQ(r.branch_count.max, 9);
  EXPECT_TRUE(r.rough_ground);
  // Every member is written: a default spec changed in one field differs.
  EXPECT_NE(forest_spec_to_json(ForestSpec{}), j);
  EXPECT_EQ(j.size(), 25u);
}

TEST(ForestSpecJson, PartialOverridesBase) {
  const ForestSpec r = forest_spec_from_json(nlohmann::json{{"density", 0.3}}, ForestSpec::preset("sparse"));
  EXPECT_EQ(r.density, 0.3);
  EXPECT_EQ(r.length, ForestSpec{}.length);
}

TEST(ForestSpecJson, ErrorsNameTheField) {
  const auto message = [](const nlohmann::json& j) -> std::string {
    try {
      forest_spec_from_json(j);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({{"densty", 0.1}}).find("densty"), std::string::npos);
  EXPECT_NE(message({{"density", "high"}}).find("ForestSpec.density"), std::string::npos);
  EXPECT_NE(message({{"trunk_radius", {0.1}}}).find("ForestSpec.trunk_radius"), std::string::npos);
  EXPECT_NE(message({{"branch_count", {0.5, 2}}}).find("ForestSpec.branch_count"), std::string::npos);
  EXPECT_NE(message({{"rough_ground", 1}}).find("ForestSpec.rough_ground"), std::string::npos);
  EXPECT_NE(message({{"density", -1.0}}).find("ForestSpec.density"), std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("object"), std::string::npos);
}

}  // namespace
}  // namespace rappids

namespace rappids {
namespace {

std::string validation_error(const ForestSpec& s) {
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Issue 11 defect 7: specs that passed validation and then took gigabytes
// (bad_alloc or the OOM killer). Each is refused from the spec, with what
// was asked for and the limit.
TEST(ForestSpec, SceneCostIsBoundedBeforeBuilding) {
  ForestSpec branches;  // 1e7 branches: 4 GB, then bad_alloc
  branches.length = 1000;
  branches.width = 100;
  branches.goal_distance = 30;
  branches.density = 0.1;
  branches.branch_count = {1000, 1000};
  EXPECT_NEAR(branches.cost().shapes, 1e4 * 1001, 1e-6);
  std::string e = validation_error(branches);
  EXPECT_EQ(e.rfind("ForestSpec.density must keep the scene within the limit of 1e+06 shapes (it would hold about "
                    "1e+07 shapes: ",
                    0),
            0u)
      << e;
  EXPECT_NE(e.find("), got 0.1"), std::string::npos) << e;

  ForestSpec trees;  // 1e6 trees of the default 0..6 branches took over 6 GB
  trees.length = 10000;
  trees.width = 1000;
  trees.density = 0.1;
  e = validation_error(trees);
  EXPECT_NE(e.find("4e+06 shapes"), std::string::npos) << e;

  ForestSpec ground;  // rough ground near the old 1e8-vertex cap took 4.7 GB
  ground.rough_ground = true;
  ground.length = 1000;
  ground.width = 1000;
  ground.density = 0.0;
  ground.ground_cell = 0.1;
  e = validation_error(ground);
  EXPECT_EQ(e.rfind("ForestSpec.ground_cell must keep the scene within the limit of ", 0), 0u) << e;
  EXPECT_NE(e.find("ground vertices"), std::string::npos) << e;
  EXPECT_NE(e.find("at ground_cell 0.1 m), got 0.1"), std::string::npos) << e;  // never "0.100000"

  // The shipped presets cost little.
  for (const auto& name : ForestSpec::preset_names()) {
    const SceneCost c = ForestSpec::preset(name).cost();
    EXPECT_LT(c.bytes, 0.01 * SceneCost::kMaxBytes) << name;
  }
}

TEST(ForestSpec, MessagesGiveTheValueInItsShortestForm) {
  ForestSpec s;
  s.density = -0.25;
  EXPECT_EQ(validation_error(s), "ForestSpec.density must be finite and >= 0, got -0.25");
  s = ForestSpec{};
  s.trunk_radius = {0.3, 0.2};
  EXPECT_EQ(validation_error(s), "ForestSpec.trunk_radius.min must be <= trunk_radius.max (0.2), got 0.3");
  s = ForestSpec{};
  s.branch_count = {0, 5000};
  EXPECT_EQ(validation_error(s), "ForestSpec.branch_count.max must be <= 1000, got 5000");
  s = ForestSpec{};
  s.goal_distance = 50.0;
  EXPECT_EQ(validation_error(s), "ForestSpec.goal_distance must be <= length (40), got 50");
}

}  // namespace
}  // namespace rappids
