// SceneSet: enumeration, lazy generation, errors.
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "scenes/forest_generator.hpp"
#include "scenes/scene_set.hpp"
#include "scenes/test/forest_test_util.hpp"

namespace rappids {
namespace {

TEST(SceneSet, EnumeratesFamiliesTimesSeeds) {
  const SceneSet set = SceneSet::from_presets({"sparse", "dense"}, 10, 3);
  ASSERT_EQ(set.size(), 6u);
  const std::vector<std::pair<std::string, std::uint64_t>> expected = {
      {"sparse", 10}, {"sparse", 11}, {"sparse", 12}, {"dense", 10}, {"dense", 11}, {"dense", 12}};
  std::set<std::pair<std::size_t, std::uint64_t>> seen;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const SceneRef r = set.at(i);
    EXPECT_EQ(r.name, expected[i].first);
    EXPECT_EQ(r.seed, expected[i].second);
    EXPECT_EQ(r.id.seed, r.seed);
    EXPECT_EQ(r.spec.density, ForestSpec::preset(r.name).density);
    EXPECT_EQ(set.index_of(r.id), i);
    EXPECT_TRUE(seen.insert({r.id.family, r.id.seed}).second);
  }
  EXPECT_THROW(set.at(6), std::out_of_range);
  EXPECT_THROW(set.index_of(SceneId{0, 13}), std::out_of_range);
  EXPECT_THROW(set.index_of(SceneId{2, 10}), std::out_of_range);
}

TEST(SceneSet, GenerateIsGenerateForest) {
  const SceneSet set = SceneSet::from_presets({"medium", "dense"}, 5, 2);
  for (std::size_t i = 0; i < set.size(); ++i) {
    const SceneRef r = set.at(i);
    test::expect_same_forest(set.generate(i), generate_forest(r.spec, r.seed));
  }
  // Different scenes differ.
  EXPECT_NE(set.generate(0).geometry.cones.size() + 1000 * set.generate(0).trees.size(),
            set.generate(3).geometry.cones.size() + 1000 * set.generate(3).trees.size());
}

// A set of 3 x 10^9 scenes is only three specs: construction and at() are
// immediate (generating them would take days).
TEST(SceneSet, HugeSetCostsNothingUntilUsed) {
  const std::uint64_t count = 1000000000ULL;
  const SceneSet set = SceneSet::from_presets({"sparse", "medium", "dense"}, 1, count);
  EXPECT_EQ(set.size(), 3 * count);
  const SceneRef last = set.at(set.size() - 1);
  EXPECT_EQ(last.name, "dense");
  EXPECT_EQ(last.seed, count);
  EXPECT_EQ(set.at(count).name, "medium");
  EXPECT_EQ(set.at(count).seed, 1u);
  EXPECT_EQ(set.generate(set.size() - 1).trees.size(), generate_forest(ForestSpec::preset("dense"), count).trees.size());
}

TEST(SceneSet, Errors) {
  EXPECT_THROW(SceneSet({}, 0, 1), std::invalid_argument);
  EXPECT_THROW(SceneSet::from_presets({"sparse"}, 0, 0), std::invalid_argument);
  EXPECT_THROW(SceneSet::from_presets({"sparse", "sparse"}, 0, 1), std::invalid_argument);
  EXPECT_THROW(SceneSet::from_presets({"nope"}, 0, 1), std::invalid_argument);
  EXPECT_THROW(SceneSet::from_presets({"sparse"}, ~0ULL, 2), std::invalid_argument);
  EXPECT_NO_THROW(SceneSet::from_presets({"sparse"}, ~0ULL, 1));
  EXPECT_THROW(SceneSet({{"", ForestSpec{}}}, 0, 1), std::invalid_argument);
  ForestSpec bad;
  bad.trunk_radius = {0.3, 0.1};
  try {
    SceneSet({{"mine", bad}}, 0, 1);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mine"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ForestSpec.trunk_radius"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace rappids
