#pragma once
// How hard a scene is to fly through, from its geometry and mission alone
// (issue 15 part 4): BARN-style metrics (Perille et al. 2020), AvoidBench-
// style traversability and relative gap (Yu et al. 2023) and our forward-view
// metrics for a memoryless depth-image planner. Every distance comes from the
// exact ground truth (scenes/ground_truth.hpp); paths are searched in the
// flight slice (flight_slice.hpp). Only SceneGeometry + Mission are needed,
// so mesh scenes get the same metrics. Deterministic (no threads, no
// randomness). Definitions and units: docs/DESIGN.md "Scene difficulty".
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/difficulty/greedy_walk.hpp"
#include "metrics/difficulty/ray_fans.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/mission.hpp"

namespace rappids {

struct DifficultyConfig {
  double physical_radius = 0.3;   ///< vehicle radius: free space, shortest path [m] (EpisodeSettings.physical_radius_m)
  double grid_cell = 0.1;         ///< flight-slice cell side [m]
  double sample_spacing = 0.5;    ///< spacing of the samples along paths [m]
  double clearance_step = 0.01;   ///< spacing of the straight path's clearance samples [m]
  int rays = 16;                  ///< rays per fan (even, >= 4)
  double range = 10.0;            ///< rays and distances are capped here (camera max range) [m]
  double dispersion_range = 3.0;  ///< a ray "hits" for dispersion if shorter than this [m]
  ForwardViewSpec view;           ///< the camera and planner the forward view models
  /// The greedy walks (greedy_walk.hpp): its view, planning radius and
  /// physical radius are taken from `view` and physical_radius.
  GreedyWalkSpec walk;
  int walk_starts = 9;            ///< walks from start + offsets across the path, evenly in [-spread, spread]
  double walk_spread = 1.0;       ///< [m] (inside the start's clearing)
  void validate() const;          ///< std::invalid_argument naming field and value
  GreedyWalkSpec walk_spec() const;  ///< `walk` with view and physical_radius filled in
};

/// The metrics of one scene. "Path" means the shortest collision-free path
/// for the physical radius when one exists, else the straight segment.
struct SceneDifficulty {
  // BARN-style
  double straight_min_clearance = 0.0;  ///< min obstacle distance on the straight start-goal segment [m]
  double straight_mean_clearance = 0.0; ///< its mean (BARN's distance to closest obstacle) [m]
  double visibility = 0.0;              ///< mean ray length over the path's samples and a fan of rays [m]
  double dispersion = 0.0;              ///< mean alternations hit/free within dispersion_range [1]
  double characteristic_dimension = 0.0;  ///< mean narrowest axis (two opposite rays) [m]
  bool path_found = false;              ///< a collision-free path for the physical radius exists
  double shortest_path_m = 0.0;         ///< its length [m] (NaN if none)
  double tortuosity = 0.0;              ///< its length / the straight distance [1] (NaN if none)
  // AvoidBench-style
  double traversability = 0.0;          ///< mean obstacle distance over the slice's free cells [m]
  double relative_gap = 0.0;            ///< widest passage's gap (2 b) / vehicle diameter [1]
  double mean_relative_gap = 0.0;       ///< mean gap across the path / vehicle diameter [1]
  double blocked_area_fraction = 0.0;   ///< share of the slice's area not free for the physical radius [1]
  // Ours: the forward view toward the goal along the path
  double view_free_share = 0.0;         ///< mean share of view directions free to view.depth [1]
  double view_blocked_fraction = 0.0;   ///< share of path samples with no direction free to view.depth [1]
  double view_best_depth = 0.0;         ///< mean of the largest free depth over the view [m]
  double greedy_progress = 0.0;         ///< mean progress share of the greedy walks [1]
  double greedy_reach_share = 0.0;      ///< share of the greedy walks that reach the goal [1]
  double greedy_min_share = 0.0;        ///< mean over the walks of their smallest usable-direction share [1]
  int path_samples = 0;                 ///< samples the path metrics averaged over
};

SceneDifficulty scene_difficulty(const GroundTruth& truth, const Mission& mission, const DifficultyConfig& config);

/// The metric names in output order (the keys of difficulty_json besides
/// path_found and path_samples), each with its unit: what reports tabulate.
struct DifficultyMetricInfo {
  const char* name;
  const char* unit;
  const char* harder;  ///< "lower" or "higher": which way the scene gets harder
};
const std::vector<DifficultyMetricInfo>& difficulty_metrics();

/// {"straight_min_clearance_m": ..., ...}: every field, NaN as null.
nlohmann::json difficulty_json(const SceneDifficulty& d);
nlohmann::json difficulty_config_json(const DifficultyConfig& c);

}  // namespace rappids
