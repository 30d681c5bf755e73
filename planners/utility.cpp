#include "planners/utility.hpp"

namespace rappids {

void ExplorationUtility::begin_frame(const UtilityContext& ctx) {
  const double n = ctx.goal_C.norm();
  e_ = n > 0.0 ? Eigen::Vector3d(ctx.goal_C / n) : Eigen::Vector3d::UnitZ();
}

double ExplorationUtility::evaluate(const Candidate& c, const Trajectory* /*traj*/) const {
  return c.pT_C.dot(e_) / c.T;
}

void GoalProgressUtility::begin_frame(const UtilityContext& ctx) {
  goal_ = ctx.goal_C;
  d0_ = goal_.norm();
}

double GoalProgressUtility::evaluate(const Candidate& c, const Trajectory* /*traj*/) const {
  return (d0_ - (c.pT_C - goal_).norm()) / c.T;
}

std::unique_ptr<Utility> make_exploration_utility(const StrategyParams& params) {
  ParamReader r(params, "exploration");
  r.finish();
  return std::make_unique<ExplorationUtility>();
}

std::unique_ptr<Utility> make_goal_progress_utility(const StrategyParams& params) {
  ParamReader r(params, "goal-progress");
  r.finish();
  return std::make_unique<GoalProgressUtility>();
}

}  // namespace rappids
