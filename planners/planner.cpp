#include "planners/planner.hpp"

#include <chrono>
#include <climits>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "scenes/check.hpp"

namespace rappids {

std::string_view to_string(PlanExit e) {
  switch (e) {
    case PlanExit::kFound: return "found";
    case PlanExit::kNothingPassed: return "nothing_passed";
    case PlanExit::kOutOfTime: return "out_of_time";
  }
  return "unknown";
}

CandidateStatus PlanResult::rejected_most() const {
  CandidateStatus most = CandidateStatus::kCollisionFree;
  std::uint64_t n = 0;
  for (const CandidateStatus s : kAllCandidateStatuses)
    if (s != CandidateStatus::kCollisionFree && status[s] > n) {
      most = s;
      n = status[s];
    }
  return most;
}

void PlannerBudget::validate() const {
  fields::validate(*this, "PlannerBudget");
  if (max_candidates == -1 && max_time_s == -1.0 && max_model_time_s == -1.0)
    throw std::invalid_argument(
        "PlannerBudget: max_candidates, max_time_s and max_model_time_s are all unlimited (-1)");
}

void PlannerConfig::validate() const {
  if (sampler.empty()) throw std::invalid_argument("PlannerConfig.sampler is empty");
  if (utility.empty()) throw std::invalid_argument("PlannerConfig.utility is empty");
  input_limits.validate();
  velocity_limit.validate();
  collision.validate();
  budget.validate();
  if (platform) platform->validate();
  if (budget.max_model_time_s > 0.0 && !platform)
    throw std::invalid_argument("PlannerConfig: budget.max_model_time_s is set but there is no platform to model it on");
  // Without a count limit only the modelled time ends the search: each batch must cost something.
  if (budget.max_model_time_s > 0.0 && budget.max_candidates == -1 && budget.max_time_s == -1.0 &&
      !((*platform)[CostKind::kCandidateSampled] > 0.0))
    throw std::invalid_argument("PlannerConfig: platform '" + platform->name +
                                "' costs nothing per candidate_sampled, so max_model_time_s alone never ends the search");
}

Planner::Planner(const PlannerConfig& config) : Planner(config, make_builtin_strategy_registry()) {}

Planner::Planner(const PlannerConfig& config, const StrategyRegistry& registry)
    : cfg_((config.validate(), config)),
      sampler_(registry.make_sampler(config.sampler, config.sampler_params)),
      utility_(registry.make_utility(config.utility, config.utility_params)),
      checker_(config.collision) {}

namespace {
using Clock = std::chrono::steady_clock;
inline double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

PlanResult Planner::plan(const PlannerInput& in) {
  if (in.depth == nullptr) throw std::invalid_argument("PlannerInput.depth is null");
  const Clock::time_point start = Clock::now();
  const bool timed = cfg_.budget.max_time_s > 0.0;
  const Clock::time_point deadline =
      timed ? start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg_.budget.max_time_s))
            : Clock::time_point::max();
  const bool measure = cfg_.measure_stage_times;
  const bool modelled = cfg_.budget.max_model_time_s > 0.0;

  checker_.reset(*in.depth, in.intrinsics);
  SamplerContext sctx;
  sctx.depth = in.depth;
  sctx.intrinsics = &in.intrinsics;
  sctx.v0_C = in.v0_C;
  sctx.a0_C = in.a0_C;
  sctx.goal_C = in.goal_C;
  sampler_->begin_frame(sctx);
  UtilityContext uctx;
  uctx.goal_C = in.goal_C;
  utility_->begin_frame(uctx);
  const bool needs_traj = utility_->needs_trajectory();

  PlanResult res;
  PlanCostCounts& cost = res.cost;  // the planner's own kinds; the checker counts its own
  cost[CostKind::kFrame] = 1;
  cost[CostKind::kImagePixel] = static_cast<std::uint64_t>(in.depth->width) * static_cast<std::uint64_t>(in.depth->height);
  // The modelled budget is spent once the operations so far cost it.
  auto model_spent = [&] {
    return modelled && modelled_seconds(cost + checker_.counts(), *cfg_.platform) >= cfg_.budget.max_model_time_s;
  };
  Rng rng(in.seed);
  double best = in.utility_to_beat ? *in.utility_to_beat : -std::numeric_limits<double>::infinity();
  const Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  const int cap = cfg_.budget.max_candidates > 0 ? cfg_.budget.max_candidates : INT_MAX;
  int evaluated = 0;
  bool out_of_time = false;
  auto count = [&res](CandidateStatus s) { ++res.status[s]; };

  while (evaluated < cap && !out_of_time) {
    if (timed && Clock::now() >= deadline) break;
    if (model_spent()) {
      out_of_time = true;
      break;
    }
    const int n = std::min(kBatch, cap - evaluated);
    cost[CostKind::kCandidateSampled] += static_cast<std::uint64_t>(n);
    if (needs_traj) cost[CostKind::kTrajectoryBuilt] += static_cast<std::uint64_t>(n);
    Clock::time_point t0 = measure ? Clock::now() : Clock::time_point{};
    for (int i = 0; i < n; ++i) cand_[i] = sampler_->sample(sctx, rng);
    Clock::time_point t1 = measure ? Clock::now() : Clock::time_point{};
    if (needs_traj) {
      for (int i = 0; i < n; ++i) {
        traj_[i] = Trajectory(p0, in.v0_C, in.a0_C, cand_[i].pT_C, cand_[i].T);
        util_[i] = utility_->evaluate(cand_[i], &traj_[i]);
      }
    } else {
      for (int i = 0; i < n; ++i) util_[i] = utility_->evaluate(cand_[i], nullptr);
    }
    Clock::time_point t2 = measure ? Clock::now() : Clock::time_point{};
    if (measure) {
      res.times.sampling_s += seconds(t0, t1);
      res.times.cost_s += seconds(t1, t2);
    }
    for (int i = 0; i < n; ++i) {
      // 1. cost
      if (!(util_[i] > best)) {
        count(CandidateStatus::kHigherCost);
        ++evaluated;
        continue;
      }
      const Clock::time_point a = (measure || timed) ? Clock::now() : Clock::time_point{};
      if ((timed && a >= deadline) || model_spent()) {
        out_of_time = true;
        break;
      }
      ++evaluated;
      // 2. input feasibility (in C, with gravity in C)
      if (!needs_traj) {
        traj_[i] = Trajectory(p0, in.v0_C, in.a0_C, cand_[i].pT_C, cand_[i].T);
        ++cost[CostKind::kTrajectoryBuilt];
      }
      ++cost[CostKind::kFeasibilityCheck];
      const Trajectory& traj = traj_[i];
      const InputFeasibilityWork fw = check_input_feasibility_work(traj, in.gravity_C, cfg_.input_limits);
      cost[CostKind::kFeasibilitySection] += static_cast<std::uint64_t>(fw.sections);
      const bool feasible = fw.result == InputFeasibility::kFeasible;
      const Clock::time_point b = measure ? Clock::now() : Clock::time_point{};
      if (measure) res.times.feasibility_s += seconds(a, b);
      if (!feasible) {
        count(CandidateStatus::kInputInfeasible);
        continue;
      }
      // 3. velocity admissibility, per axis of the world frame
      if (cfg_.velocity_limit.enabled) ++cost[CostKind::kVelocityCheck];
      const bool admissible =
          !cfg_.velocity_limit.enabled ||
          velocity_admissible(traj.transformed(in.R_WC, Eigen::Vector3d::Zero()), cfg_.velocity_limit);
      const Clock::time_point c = measure ? Clock::now() : Clock::time_point{};
      if (measure) res.times.velocity_s += seconds(b, c);
      if (!admissible) {
        count(CandidateStatus::kVelocityInadmissible);
        continue;
      }
      // 4. collision
      const bool free = checker_.is_collision_free(traj);
      if (measure) res.times.collision_s += seconds(c, Clock::now());
      if (!free) {
        count(CandidateStatus::kInCollision);
        continue;
      }
      count(CandidateStatus::kCollisionFree);
      best = util_[i];
      res.exit = PlanExit::kFound;
      res.trajectory = traj;
      res.utility = util_[i];
    }
  }
  res.candidates = evaluated;
  res.out_of_time = out_of_time || (timed && evaluated < cap);
  cost += checker_.counts();
  if (cfg_.platform) res.model_time_s = modelled_seconds(cost, *cfg_.platform);
  if (!res.found()) res.exit = res.out_of_time ? PlanExit::kOutOfTime : PlanExit::kNothingPassed;
  res.pyramids_built = checker_.stats().pyramids_built;
  res.times.pyramid_s = checker_.stats().inflation_time_s;
  res.total_time_s = seconds(start, Clock::now());
  return res;
}

}  // namespace rappids
