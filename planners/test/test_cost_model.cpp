// The compute-cost model: operation counts, modelled time, budgets in modelled time.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "planners/cost_model.hpp"
#include "planners/planner.hpp"
#include "planners/test/test_pyramid_synthetic.hpp"

namespace rappids {
namespace {

PlannerInput input_for(const DepthImage& img, std::uint64_t seed) {
  PlannerInput in;
  in.depth = &img;
  in.goal_C = Eigen::Vector3d(0.5, -0.3, 20.0);
  in.v0_C = Eigen::Vector3d(0.1, 0.0, 1.0);
  Eigen::Matrix3d R;  // camera looking along world +x
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  in.R_WC = R;
  in.gravity_C = R.transpose() * Eigen::Vector3d(0, 0, -9.81);
  in.seed = seed;
  return in;
}

PlatformProfile test_profile() {
  PlatformProfile p;
  p.name = "test";
  for (int i = 0; i < kNumCostKinds; ++i) p.seconds_per[static_cast<std::size_t>(i)] = 1e-9 * (i + 1);
  p[CostKind::kCandidateSampled] = 1e-7;
  p[CostKind::kInflation] = 2e-6;
  p.provenance = "unit test";
  return p;
}

TEST(CostModel, ModelledTimeIsTheSumOfCountTimesCost) {
  const PlatformProfile p = test_profile();
  PlanCostCounts a, b;
  EXPECT_EQ(modelled_seconds(a, p), 0.0);
  double expected = 0.0;
  for (int i = 0; i < kNumCostKinds; ++i) {
    a.n[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(3 * i + 1);
    b.n[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(i * i);
    expected += (3 * i + 1) * p.seconds_per[static_cast<std::size_t>(i)];
  }
  EXPECT_DOUBLE_EQ(modelled_seconds(a, p), expected);
  // Pure and linear: the same inputs give the same bits; sums add.
  EXPECT_EQ(modelled_seconds(a, p), modelled_seconds(a, p));
  EXPECT_NEAR(modelled_seconds(a + b, p), modelled_seconds(a, p) + modelled_seconds(b, p), 1e-18);
  EXPECT_DOUBLE_EQ(modelled_seconds(a, scaled_profile(p, 2.5, "x")), 2.5 * modelled_seconds(a, p));
  // One kind alone costs its count times its price.
  PlanCostCounts one;
  one[CostKind::kScanPixel] = 1000;
  EXPECT_DOUBLE_EQ(modelled_seconds(one, p), 1000 * p[CostKind::kScanPixel]);
}

TEST(CostModel, ProfileValidationNamesTheField) {
  PlatformProfile p = test_profile();
  p[CostKind::kGrowPixel] = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("PlatformProfile.seconds_per.grow_pixel must be finite and >= 0"),
              std::string::npos)
        << e.what();
  }
  auto message = [](const PlatformProfile& profile) {
    try {
      profile.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  p = test_profile();
  p[CostKind::kGrowPixel] = -0.25;
  EXPECT_EQ(message(p), "PlatformProfile.seconds_per.grow_pixel must be finite and >= 0 [s], got -0.25");
  p = test_profile();
  p.name.clear();
  EXPECT_EQ(message(p), "PlatformProfile.name must not be empty, got \"\"");
  p = test_profile();
  p.seconds_per.fill(0.0);
  EXPECT_EQ(message(p), "PlatformProfile.seconds_per must hold a cost > 0 (profile '" + p.name + "'), got all 0");
  EXPECT_THROW(scaled_profile(test_profile(), 0.0, "x"), std::invalid_argument);
  PlannerConfig cfg;
  cfg.budget.max_model_time_s = 0.002;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);  // no platform
  cfg.platform = test_profile();
  EXPECT_NO_THROW(cfg.validate());
  cfg.budget.max_candidates = -1;
  cfg.platform->seconds_per[static_cast<std::size_t>(CostKind::kCandidateSampled)] = 0.0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);  // the search would never end
  cfg.budget.max_model_time_s = -2.0;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
}

TEST(CostModel, PlannerCountsAreConsistentWithItsStatuses) {
  const PinholeIntrinsics K;
  Rng rng(5);
  const DepthImage img = testing::random_scene(K, rng, false);
  PlannerConfig cfg;
  cfg.budget.max_candidates = 700;
  Planner planner(cfg);
  const PlanResult r = planner.plan(input_for(img, 11));
  const PlanCostCounts& c = r.cost;
  EXPECT_EQ(c[CostKind::kFrame], 1u);
  EXPECT_EQ(c[CostKind::kImagePixel], static_cast<std::uint64_t>(K.width) * K.height);
  EXPECT_EQ(c[CostKind::kCandidateSampled], 700u);
  const std::uint64_t past_cost = r.status.total() - r.status.higher_cost;
  EXPECT_EQ(c[CostKind::kFeasibilityCheck], past_cost);
  EXPECT_GE(c[CostKind::kFeasibilitySection], r.status.total() - r.status.higher_cost - r.status.input_infeasible)
      << "every passed check bounded at least one section";
  EXPECT_EQ(c[CostKind::kTrajectoryBuilt], past_cost);  // goal progress needs no trajectory for its cost
  EXPECT_EQ(c[CostKind::kVelocityCheck], past_cost - r.status.input_infeasible);
  EXPECT_EQ(c[CostKind::kCollisionCheck], r.status.in_collision + r.status.collision_free);
  EXPECT_EQ(static_cast<long>(c[CostKind::kCollisionCheck]), planner.collision_checker().stats().checks);
  const auto& st = planner.collision_checker().stats();
  EXPECT_EQ(c[CostKind::kInflation],
            static_cast<std::uint64_t>(st.pyramids_built + st.inflation_failures + st.near_duplicates))
      << "every inflation attempt that reached the inflater";
  EXPECT_GE(c[CostKind::kCollisionStep], c[CostKind::kInflation]);
  EXPECT_GT(c[CostKind::kScanPixel], 0u);
  EXPECT_TRUE(std::isnan(r.model_time_s));  // no platform
  // The same input gives the same counts; a platform only adds the modelled time.
  cfg.platform = test_profile();
  Planner modelled(cfg);
  const PlanResult m = modelled.plan(input_for(img, 11));
  EXPECT_EQ(m.cost, r.cost);
  EXPECT_EQ(m.model_time_s, modelled_seconds(r.cost, test_profile()));
}

TEST(CostModel, ModelBudgetStopsThePlannerDeterministically) {
  const PinholeIntrinsics K;
  Rng rng(8);
  const DepthImage img = testing::random_scene(K, rng, false);
  PlannerConfig unlimited;
  unlimited.platform = test_profile();
  unlimited.budget.max_candidates = 4000;
  const PlanResult full = Planner(unlimited).plan(input_for(img, 3));
  PlannerConfig half = unlimited;
  half.budget.max_candidates = 2000;
  const double budget = Planner(half).plan(input_for(img, 3)).model_time_s;
  ASSERT_LT(budget, full.model_time_s);
  PlannerConfig cfg = unlimited;
  cfg.budget.max_candidates = -1;
  cfg.budget.max_model_time_s = budget;
  const PlanResult r = Planner(cfg).plan(input_for(img, 3));
  EXPECT_TRUE(r.out_of_time);
  EXPECT_GT(r.candidates, 0);
  EXPECT_LT(r.candidates, full.candidates);
  // It stopped because the modelled time was spent, and no earlier: the
  // search without its last checked candidate had not spent it.
  EXPECT_GE(r.model_time_s, budget);
  const std::uint64_t checked = r.cost[CostKind::kFeasibilityCheck];
  ASSERT_GT(checked, 1u);
  for (int j = r.candidates - 1; j > 0; --j) {
    PlannerConfig fewer = unlimited;
    fewer.budget.max_candidates = j;
    PlanResult p = Planner(fewer).plan(input_for(img, 3));
    if (p.cost[CostKind::kFeasibilityCheck] >= checked) continue;
    ASSERT_EQ(p.cost[CostKind::kFeasibilityCheck], checked - 1);
    // The candidate index j was checked with its batch of 64 sampled.
    p.cost[CostKind::kCandidateSampled] = static_cast<std::uint64_t>((j / 64 + 1) * 64);
    EXPECT_LT(modelled_seconds(p.cost, test_profile()), budget);
    break;
  }
  // Exactly the first r.candidates candidates of the count-limited search.
  PlannerConfig counted = unlimited;
  counted.budget.max_candidates = r.candidates;
  const PlanResult c = Planner(counted).plan(input_for(img, 3));
  EXPECT_EQ(c.status, r.status);
  EXPECT_EQ(c.found(), r.found());
  if (c.found()) {
    EXPECT_EQ(c.utility, r.utility);
  }
  // Repeats and concurrent planners give the same bits.
  PlanResult t1, t2;
  std::thread a([&] { t1 = Planner(cfg).plan(input_for(img, 3)); });
  std::thread b([&] { t2 = Planner(cfg).plan(input_for(img, 3)); });
  a.join();
  b.join();
  for (const PlanResult* x : {&t1, &t2}) {
    EXPECT_EQ(x->cost, r.cost);
    EXPECT_EQ(x->status, r.status);
    EXPECT_EQ(x->model_time_s, r.model_time_s);
  }
  // A larger budget evaluates at least as many candidates.
  cfg.budget.max_model_time_s = 2 * budget;
  EXPECT_GE(Planner(cfg).plan(input_for(img, 3)).candidates, r.candidates);
}

}  // namespace
}  // namespace rappids
