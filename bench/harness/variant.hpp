#pragma once
// Planner variants: named, fully resolved choices of the paper's changes.
// A variant is applied on top of a base EpisodeConfig (camera, vehicle
// physics, budget) to give the configuration one episode runs with.
#include <string>
#include <vector>

#include "bench/harness/episode_config.hpp"
#include "bench/sim/acceleration_source.hpp"
#include "bench/sim/thrust_adaptation.hpp"
#include "bench/sim/yaw_policy.hpp"
#include "planners/strategy_registry.hpp"

namespace rappids {

/// The six switches the paper changes, plus strategy parameters. Defaults
/// are the paper's system.
struct VariantSpec {
  std::string name = "paper";
  std::string sampler = "fov-margin";      ///< a registered sampler: full-fov | fov-margin | ...
  StrategyParams sampler_params;           ///< empty: the sampler's defaults
  std::string utility = "goal-progress";   ///< a registered utility: exploration | goal-progress | ...
  StrategyParams utility_params;
  AccelerationSource acceleration = AccelerationSource::kThrustCommand;  ///< planner a0
  YawMode yaw = YawMode::kGoal;
  bool velocity_check = true;              ///< per-axis |v| <= v_max (the paper); false = off
  double v_max_mps = 3.0;                  ///< [m/s]
  ThrustAdaptationMode adaptation = ThrustAdaptationMode::kKvKm;

  /// Throws std::invalid_argument naming the field (strategy names are
  /// checked against `registry`).
  void validate(const StrategyRegistry& registry) const;
  /// `base` with this variant's choices applied.
  EpisodeConfig apply(EpisodeConfig base) const;
  bool operator==(const VariantSpec&) const = default;
};

/// The original planner: full FOV, exploration utility, IMU acceleration,
/// fixed yaw, no velocity check, no thrust adaptation.
VariantSpec rappids_variant();
/// All of the paper's changes.
VariantSpec paper_variant();

/// The predefined variants: `rappids`, `paper`, and the one-change
/// ablations from each side: `rappids+<change>` adds one of the paper's
/// changes to rappids, `paper-<change>` removes one from paper, for
/// change in fov-margin, goal-progress, thrust-command, goal-yaw,
/// velocity-check, thrust-adaptation.
std::vector<VariantSpec> predefined_variants();
/// One predefined variant by name; throws std::invalid_argument listing the names.
VariantSpec predefined_variant(const std::string& name);

}  // namespace rappids
