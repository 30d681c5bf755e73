#pragma once
// Utilities that rank candidate trajectories (larger is better). The
// trajectory starts at p0 = origin of C.
#include <memory>

#include <Eigen/Core>

#include "planners/sampler.hpp"
#include "planners/strategy_registry.hpp"
#include "planners/trajectory.hpp"

namespace rappids {

struct UtilityContext {
  Eigen::Vector3d goal_C = Eigen::Vector3d::Zero();  ///< goal G in C [m]
};

class Utility {
 public:
  virtual ~Utility() = default;
  /// Called once per frame before evaluate().
  virtual void begin_frame(const UtilityContext& ctx) = 0;
  /// Whether evaluate() needs the candidate's trajectory. If not, the
  /// planner ranks candidates before building trajectories (much cheaper).
  virtual bool needs_trajectory() const { return false; }
  /// `traj` is non-null iff needs_trajectory().
  virtual double evaluate(const Candidate& c, const Trajectory* traj) const = 0;
};

/// RAPPIDS: average speed along the exploration direction e (unit vector
/// toward the goal; the camera axis z if the goal is at p0):
/// U = (pT - p0) . e / T [m/s].
class ExplorationUtility : public Utility {
 public:
  void begin_frame(const UtilityContext& ctx) override;
  double evaluate(const Candidate& c, const Trajectory* traj) const override;

 private:
  Eigen::Vector3d e_ = Eigen::Vector3d::UnitZ();
};

/// The paper: U = (|p0 - G| - |pT - G|) / T [m/s].
class GoalProgressUtility : public Utility {
 public:
  void begin_frame(const UtilityContext& ctx) override;
  double evaluate(const Candidate& c, const Trajectory* traj) const override;

 private:
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  double d0_ = 0.0;
};

/// Factories for the registry (neither takes parameters).
std::unique_ptr<Utility> make_exploration_utility(const StrategyParams& params);
std::unique_ptr<Utility> make_goal_progress_utility(const StrategyParams& params);

}  // namespace rappids
