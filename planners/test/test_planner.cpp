// The planner, its strategies and the registry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "planners/planner.hpp"
#include "planners/test/test_pyramid_synthetic.hpp"

namespace rappids {
namespace {

// Camera looking along world +x: x_C -> -y_W, y_C -> -z_W, z_C -> x_W.
Eigen::Matrix3d R_WC_forward() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  return R;
}

PlannerInput make_input(const DepthImage& img, const Eigen::Vector3d& goal_C, std::uint64_t seed) {
  PlannerInput in;
  in.depth = &img;
  in.goal_C = goal_C;
  in.v0_C = Eigen::Vector3d(0.1, 0.0, 1.0);
  in.R_WC = R_WC_forward();
  in.gravity_C = in.R_WC.transpose() * Eigen::Vector3d(0, 0, -9.81);
  in.seed = seed;
  return in;
}

TEST(Planner, EmptySkySceneHeadsToTheGoal) {
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);  // sky
  PlannerConfig cfg;
  Planner planner(cfg);
  const Eigen::Vector3d goal(1.0, -0.5, 25.0);
  const PlanResult r = planner.plan(make_input(img, goal, 3));
  ASSERT_TRUE(r.found());
  const Eigen::Vector3d pT = r.trajectory.position(r.trajectory.duration());
  EXPECT_LT((pT - goal).norm(), goal.norm() - 1.0);
  EXPECT_EQ(r.candidates, cfg.budget.max_candidates);
  EXPECT_EQ(static_cast<int>(r.status.total()), r.candidates);
  EXPECT_GE(r.status[CandidateStatus::kCollisionFree], 1);
  EXPECT_GE(r.pyramids_built, 1);
  // The result is the trajectory the checks accepted.
  EXPECT_EQ(check_input_feasibility(r.trajectory, make_input(img, goal, 3).gravity_C, cfg.input_limits),
            InputFeasibility::kFeasible);
  EXPECT_TRUE(velocity_admissible(r.trajectory.transformed(R_WC_forward(), Eigen::Vector3d::Zero()),
                                  cfg.velocity_limit));
  const auto& t = r.times;
  EXPECT_GE(t.sampling_s, 0.0);
  EXPECT_LE(t.sampling_s + t.cost_s + t.feasibility_s + t.velocity_s + t.collision_s, r.total_time_s + 1e-9);
}

TEST(Planner, SameSeedSameResultAcrossPlannersAndFrames) {
  const PinholeIntrinsics K;
  Rng rng(9);
  const DepthImage img = testing::random_scene(K, rng, false);
  PlannerConfig cfg;
  cfg.budget.max_candidates = 3000;
  Planner a(cfg), b(cfg);
  const PlannerInput in = make_input(img, {0, 0, 20}, 42);
  const DepthImage sky(K.width, K.height);
  b.plan(make_input(sky, {0, 0, 20}, 7));  // an earlier frame must not matter
  const PlanResult ra = a.plan(in), rb = b.plan(in);
  ASSERT_EQ(ra.found(), rb.found());
  EXPECT_EQ(ra.status, rb.status);
  EXPECT_EQ(ra.pyramids_built, rb.pyramids_built);
  EXPECT_EQ(ra.utility, rb.utility);
  if (ra.found()) {
    for (int ax = 0; ax < 3; ++ax) EXPECT_EQ(ra.trajectory.coeffs(ax), rb.trajectory.coeffs(ax));
    EXPECT_EQ(ra.trajectory.duration(), rb.trajectory.duration());
  }
  const PlanResult rc = a.plan(make_input(img, {0, 0, 20}, 43));
  EXPECT_NE(rc.status, ra.status);  // another seed, other candidates
}

// Records every candidate it hands out (wrapping a FovSampler).
class RecordingSampler : public Sampler {
 public:
  explicit RecordingSampler(std::vector<Candidate>* log) : inner_(0.1, EndpointRanges{}), log_(log) {}
  void begin_frame(const SamplerContext& ctx) override { inner_.begin_frame(ctx); }
  Candidate sample(const SamplerContext& ctx, Rng& rng) override {
    const Candidate c = inner_.sample(ctx, rng);
    log_->push_back(c);
    return c;
  }

 private:
  FovSampler inner_;
  std::vector<Candidate>* log_;
};

TEST(Planner, UtilitiesRankAsDefined) {
  // On a sky image the checks do not depend on the pyramids made so far, so
  // the best candidate can be found independently of the planner.
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);
  const Eigen::Vector3d goal(0.3, 0.2, 2.6);  // near: the two utilities disagree
  Eigen::Vector3d best_end[2];
  int k = 0;
  for (const char* name : {"exploration", "goal-progress"}) {
    std::vector<Candidate> log;
    StrategyRegistry reg = make_builtin_strategy_registry();
    reg.register_sampler("recording", [&log](const StrategyParams&) {
      return std::unique_ptr<Sampler>(new RecordingSampler(&log));
    });
    PlannerConfig cfg;
    cfg.sampler = "recording";
    cfg.utility = name;
    cfg.budget.max_candidates = 500;
    Planner planner(cfg, reg);
    const PlannerInput in = make_input(img, goal, 5);
    const PlanResult r = planner.plan(in);
    ASSERT_EQ(static_cast<int>(log.size()), 500);
    // Independent evaluation of every candidate.
    PyramidCollisionChecker cc(cfg.collision);
    cc.reset(img, K);
    double best = -1e300;
    int passing = 0;
    for (const Candidate& c : log) {
      const double u = std::string(name) == "exploration" ? c.pT_C.dot(goal.normalized()) / c.T
                                                          : (goal.norm() - (c.pT_C - goal).norm()) / c.T;
      const Trajectory traj(Eigen::Vector3d::Zero(), in.v0_C, in.a0_C, c.pT_C, c.T);
      if (check_input_feasibility(traj, in.gravity_C, cfg.input_limits) != InputFeasibility::kFeasible) continue;
      if (!velocity_admissible(traj.transformed(in.R_WC, Eigen::Vector3d::Zero()), cfg.velocity_limit)) continue;
      if (!cc.is_collision_free(traj)) continue;
      ++passing;
      best = std::max(best, u);
    }
    ASSERT_GT(passing, 0);
    ASSERT_TRUE(r.found());
    EXPECT_NEAR(r.utility, best, 1e-12) << name;
    best_end[k++] = r.trajectory.position(r.trajectory.duration());
  }
  // Goal progress ends nearer the goal than exploration, which overshoots.
  EXPECT_LT((best_end[1] - goal).norm(), (best_end[0] - goal).norm());
}

TEST(Planner, UtilityToBeatRejectsEverythingNotBetter) {
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);
  PlannerConfig cfg;
  Planner planner(cfg);
  PlannerInput in = make_input(img, {0, 0, 20}, 1);
  in.utility_to_beat = 1e9;
  const PlanResult r = planner.plan(in);
  EXPECT_FALSE(r.found());
  EXPECT_EQ(r.status[CandidateStatus::kHigherCost], r.candidates);
  EXPECT_EQ(r.exit, PlanExit::kNothingPassed);
  EXPECT_EQ(r.rejected_most(), CandidateStatus::kHigherCost);
  EXPECT_FALSE(r.out_of_time);
  // A beatable value: the result beats it.
  in.utility_to_beat = 0.3;
  const PlanResult r2 = planner.plan(in);
  ASSERT_TRUE(r2.found());
  EXPECT_EQ(r2.exit, PlanExit::kFound);
  EXPECT_GT(r2.utility, 0.3);
}

TEST(Planner, ExitSaysWhyNothingPassed) {
  // A wall 0.8 m ahead fills the image: every candidate that is cheap
  // enough to check ends in collision.
  const PinholeIntrinsics K;
  DepthImage img(K.width, K.height);
  std::fill(img.mm.begin(), img.mm.end(), std::uint16_t{800});
  Planner planner{PlannerConfig{}};
  const PlanResult r = planner.plan(make_input(img, {0, 0, 20}, 3));
  EXPECT_FALSE(r.found());
  EXPECT_EQ(r.exit, PlanExit::kNothingPassed);
  EXPECT_GT(r.status.in_collision, 0u);
  // rejected_most is the largest rejecting count, ties to the earlier check.
  std::uint64_t most = 0;
  for (const CandidateStatus s : kAllCandidateStatuses)
    if (s != CandidateStatus::kCollisionFree) most = std::max(most, r.status[s]);
  EXPECT_EQ(r.status[r.rejected_most()], most);
  EXPECT_EQ(to_string(PlanExit::kNothingPassed), "nothing_passed");
}

TEST(Planner, VelocityLimitIsAppliedInTheWorldFrame) {
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);
  PlannerConfig cfg;
  cfg.velocity_limit.v_max = 1.2;
  Planner planner(cfg);
  const PlannerInput in = make_input(img, {0, 0, 20}, 2);
  const PlanResult r = planner.plan(in);
  EXPECT_GT(r.status[CandidateStatus::kVelocityInadmissible], 0);
  ASSERT_TRUE(r.found());
  const Eigen::Vector3d vmax = max_abs_axis_velocity(r.trajectory.transformed(in.R_WC, Eigen::Vector3d::Zero()));
  EXPECT_LE(vmax.maxCoeff(), 1.2 + 1e-9);
}

TEST(Planner, TimeBudgetStopsThePlanner) {
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);
  PlannerConfig cfg;
  cfg.budget.max_candidates = -1;
  cfg.budget.max_time_s = 0.002;
  Planner planner(cfg);
  // On a loaded machine the 2 ms can pass before the first candidate (the
  // thread preempted during set-up); every try must still stop on time, and
  // one of three must have evaluated candidates.
  int max_candidates = 0;
  for (int attempt = 0; attempt < 3 && max_candidates == 0; ++attempt) {
    const PlanResult r = planner.plan(make_input(img, {0, 0, 20}, 4));
    max_candidates = std::max(max_candidates, r.candidates);
    EXPECT_EQ(static_cast<int>(r.status.total()), r.candidates);
    EXPECT_LT(r.total_time_s, 0.05);
    EXPECT_TRUE(r.out_of_time);  // an unlimited count: only the time can stop it
    EXPECT_NE(r.exit, PlanExit::kNothingPassed);
  }
  EXPECT_GT(max_candidates, 0);
  cfg.budget.max_time_s = -1;
  EXPECT_THROW(cfg.validate(), std::invalid_argument);
}

TEST(Strategies, RegistryNamesErrorsAndParams) {
  StrategyRegistry reg = make_builtin_strategy_registry();
  const auto names = reg.names();
  EXPECT_EQ(names.samplers, (std::vector<std::string>{"depth-room", "fov-margin", "full-fov"}));
  EXPECT_EQ(names.utilities, (std::vector<std::string>{"exploration", "goal-progress"}));
  try {
    reg.make_sampler("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("full-fov"), std::string::npos);
  }
  try {
    reg.make_sampler("fov-margin", StrategyParams{{"margin", 0.2}, {"d_maxx", 3.0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("d_maxx"), std::string::npos);
  }
  EXPECT_THROW(reg.make_utility("exploration", StrategyParams{{"x", 1}}), std::invalid_argument);
  EXPECT_THROW(reg.make_sampler("full-fov", StrategyParams{{"margin", 0.1}}), std::invalid_argument);
  EXPECT_THROW(reg.make_sampler("fov-margin", StrategyParams{{"margin", 0.6}}), std::invalid_argument);
  EXPECT_THROW(reg.make_sampler("full-fov", StrategyParams{{"d_min", 3.0}, {"d_max", 2.0}}), std::invalid_argument);
  EXPECT_THROW(reg.register_sampler("full-fov", make_full_fov_sampler), std::invalid_argument);
  PlannerConfig cfg;
  cfg.utility = "nope";
  EXPECT_THROW(Planner{cfg}, std::invalid_argument);
}

TEST(Strategies, SamplersStayInTheirWindowAndRanges) {
  const PinholeIntrinsics K;
  const DepthImage img(K.width, K.height);
  SamplerContext ctx;
  ctx.depth = &img;
  ctx.intrinsics = &K;
  const StrategyRegistry reg = make_builtin_strategy_registry();
  auto margin = reg.make_sampler("fov-margin", StrategyParams{{"d_min", 2.0}, {"d_max", 3.0}, {"T_min", 1.0}, {"T_max", 1.5}});
  auto full = reg.make_sampler("full-fov");
  margin->begin_frame(ctx);
  full->begin_frame(ctx);
  const double th0 = std::atan(-K.cx / K.fx), th1 = std::atan((K.width - K.cx) / K.fx);
  const double ph0 = std::atan(-K.cy / K.fy), ph1 = std::atan((K.height - K.cy) / K.fy);
  Rng rng(3);
  double umin = 1e9, umax = -1e9;
  for (int i = 0; i < 20000; ++i) {
    const Candidate c = margin->sample(ctx, rng);
    ASSERT_GE(c.pT_C.z(), 2.0);
    ASSERT_LT(c.pT_C.z(), 3.0);
    ASSERT_GE(c.T, 1.0);
    ASSERT_LT(c.T, 1.5);
    const double th = std::atan2(c.pT_C.x(), c.pT_C.z()), ph = std::atan2(c.pT_C.y(), c.pT_C.z());
    ASSERT_GE(th, th0 + 0.1 * (th1 - th0) - 1e-12);
    ASSERT_LE(th, th1 - 0.1 * (th1 - th0) + 1e-12);
    ASSERT_GE(ph, ph0 + 0.1 * (ph1 - ph0) - 1e-12);
    ASSERT_LE(ph, ph1 - 0.1 * (ph1 - ph0) + 1e-12);
    const Candidate f = full->sample(ctx, rng);
    const Eigen::Vector2d uv = K.project(f.pT_C);
    umin = std::min(umin, uv.x());
    umax = std::max(umax, uv.x());
  }
  EXPECT_LT(umin, 2.0);
  EXPECT_GT(umax, K.width - 2.0);
}

TEST(Strategies, UtilityFormulas) {
  Candidate c;
  c.pT_C = Eigen::Vector3d(1.0, 0.0, 3.0);
  c.T = 2.0;
  UtilityContext ctx;
  ctx.goal_C = Eigen::Vector3d(0.0, 0.0, 10.0);
  ExplorationUtility ex;
  ex.begin_frame(ctx);
  EXPECT_DOUBLE_EQ(ex.evaluate(c, nullptr), 1.5);
  GoalProgressUtility gp;
  gp.begin_frame(ctx);
  EXPECT_DOUBLE_EQ(gp.evaluate(c, nullptr), (10.0 - std::sqrt(1.0 + 49.0)) / 2.0);
}

}  // namespace
}  // namespace rappids
