#include "metrics/difficulty/scene_difficulty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "metrics/difficulty/flight_slice.hpp"
#include "scenes/check.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

void DifficultyConfig::validate() const {
  check::positive("DifficultyConfig.physical_radius", physical_radius);
  check::positive("DifficultyConfig.grid_cell", grid_cell);
  check::positive("DifficultyConfig.sample_spacing", sample_spacing);
  check::positive("DifficultyConfig.clearance_step", clearance_step);
  if (rays < 4 || rays % 2 != 0) check::fail("DifficultyConfig.rays", "must be even and >= 4", rays);
  check::positive("DifficultyConfig.range", range);
  check::positive("DifficultyConfig.dispersion_range", dispersion_range);
  if (dispersion_range > range) check::fail("DifficultyConfig.dispersion_range", "must be <= range", dispersion_range);
  view.validate();
  if (walk_starts < 1) check::fail("DifficultyConfig.walk_starts", "must be >= 1", walk_starts);
  check::non_negative("DifficultyConfig.walk_spread", walk_spread);
  walk_spec().validate();
}

GreedyWalkSpec DifficultyConfig::walk_spec() const {
  GreedyWalkSpec w = walk;
  w.view = view;
  w.physical_radius = physical_radius;
  return w;
}

SceneDifficulty scene_difficulty(const GroundTruth& truth, const Mission& mission, const DifficultyConfig& config) {
  config.validate();
  SceneDifficulty out;
  const double cap = config.range;
  const FlightSlice slice = build_flight_slice(truth, mission, config.grid_cell, config.physical_radius, cap);

  // Straight segment: obstacle distance (ground excluded) every clearance_step.
  const double straight = (mission.goal - mission.start).norm();
  {
    const int n = std::max(1, static_cast<int>(std::ceil(straight / config.clearance_step)));
    double lo = cap, sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d p = mission.start + (static_cast<double>(k) / n) * (mission.goal - mission.start);
      const double d = std::min(truth.clearance_to_trees(p), cap);
      lo = std::min(lo, d);
      sum += d;
    }
    out.straight_min_clearance = lo;
    out.straight_mean_clearance = sum / (n + 1);
  }

  // Shortest collision-free path, or the straight segment.
  const auto path = shortest_free_path(slice, truth, mission);
  out.path_found = path.has_value();
  std::vector<Eigen::Vector3d> route = path ? *path : std::vector<Eigen::Vector3d>{mission.start, mission.goal};
  if (path) {
    out.shortest_path_m = polyline_length(*path);
    out.tortuosity = out.shortest_path_m / straight;
  } else {
    out.shortest_path_m = kNaN;
    out.tortuosity = kNaN;
  }

  // Fans along the route: in the slice plane (u, v), rays from each sample.
  std::vector<double> vis, disp, chard, gaps, share, best;
  int blocked = 0, viewed = 0;
  const auto samples = sample_polyline(route, config.sample_spacing);
  for (const PathSample& s : samples) {
    const auto fan = ray_fan(truth, s.p, slice.u, slice.v, config.rays, cap);
    vis.push_back(mean(fan));
    disp.push_back(dispersion(fan, config.dispersion_range));
    chard.push_back(characteristic_dimension(fan));
    // Across the route, in the slice plane.
    Eigen::Vector3d n = slice.v - slice.v.dot(s.tangent) * s.tangent;
    n = n.norm() > 1e-9 ? n.normalized() : slice.u;
    gaps.push_back(free_ray_length(truth, s.p, n, cap) + free_ray_length(truth, s.p, -n, cap));
    // Forward view toward the goal (the paper planner yaws to the goal).
    Eigen::Vector3d f = mission.goal - s.p;
    f.z() = 0.0;
    if (f.norm() < 1.0) continue;  // within the goal tolerance: done
    const ForwardView view = forward_view(truth, s.p, f.normalized(), config.view);
    share.push_back(view.free_share);
    best.push_back(view.best_depth);
    blocked += view.free_share == 0.0 ? 1 : 0;
    ++viewed;
  }
  out.path_samples = static_cast<int>(samples.size());
  out.visibility = mean(vis);
  out.dispersion = mean(disp);
  out.characteristic_dimension = mean(chard);
  const double diameter = 2.0 * config.physical_radius;
  out.mean_relative_gap = mean(gaps) / diameter;
  out.view_free_share = mean(share);
  out.view_best_depth = mean(best);
  out.view_blocked_fraction = viewed > 0 ? static_cast<double>(blocked) / viewed : kNaN;

  // The slice: free room and the widest passage.
  double room = 0.0;
  std::size_t free = 0, inside = 0;
  for (std::size_t k = 0; k < slice.free.size(); ++k) {
    inside += slice.inside[k];
    if (slice.free[k]) {
      ++free;
      room += slice.obstacle_distance[k];
    }
  }
  out.traversability = free > 0 ? room / static_cast<double>(free) : 0.0;
  out.blocked_area_fraction = inside > 0 ? 1.0 - static_cast<double>(free) / static_cast<double>(inside) : kNaN;
  out.relative_gap = 2.0 * widest_passage(slice, mission) / diameter;

  // Greedy walks from the start and from offsets across the path.
  const GreedyWalkSpec walk = config.walk_spec();
  double progress = 0.0, min_share = 0.0;
  int reached = 0;
  for (int k = 0; k < config.walk_starts; ++k) {
    const double offset =
        config.walk_starts == 1 ? 0.0 : config.walk_spread * (2.0 * k / (config.walk_starts - 1) - 1.0);
    const GreedyWalk w = greedy_walk(truth, mission.start + offset * slice.v, mission.goal, walk);
    progress += w.progress;
    min_share += w.min_usable_share;
    reached += w.reached ? 1 : 0;
  }
  out.greedy_progress = progress / config.walk_starts;
  out.greedy_reach_share = static_cast<double>(reached) / config.walk_starts;
  out.greedy_min_share = min_share / config.walk_starts;
  return out;
}

const std::vector<DifficultyMetricInfo>& difficulty_metrics() {
  static const std::vector<DifficultyMetricInfo> kMetrics = {
      {"straight_min_clearance", "m", "lower"},
      {"straight_mean_clearance", "m", "lower"},
      {"visibility", "m", "lower"},
      {"dispersion", "1", "higher"},
      {"characteristic_dimension", "m", "lower"},
      {"tortuosity", "1", "higher"},
      {"traversability", "m", "lower"},
      {"relative_gap", "1", "lower"},
      {"mean_relative_gap", "1", "lower"},
      {"blocked_area_fraction", "1", "higher"},
      {"view_free_share", "1", "lower"},
      {"view_blocked_fraction", "1", "higher"},
      {"view_best_depth", "m", "lower"},
      {"greedy_progress", "1", "lower"},
      {"greedy_reach_share", "1", "lower"},
      {"greedy_min_share", "1", "lower"},
  };
  return kMetrics;
}

nlohmann::json difficulty_json(const SceneDifficulty& d) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return nlohmann::json{
      {"straight_min_clearance", num(d.straight_min_clearance)},
      {"straight_mean_clearance", num(d.straight_mean_clearance)},
      {"visibility", num(d.visibility)},
      {"dispersion", num(d.dispersion)},
      {"characteristic_dimension", num(d.characteristic_dimension)},
      {"path_found", d.path_found},
      {"shortest_path_m", num(d.shortest_path_m)},
      {"tortuosity", num(d.tortuosity)},
      {"traversability", num(d.traversability)},
      {"relative_gap", num(d.relative_gap)},
      {"mean_relative_gap", num(d.mean_relative_gap)},
      {"blocked_area_fraction", num(d.blocked_area_fraction)},
      {"view_free_share", num(d.view_free_share)},
      {"view_blocked_fraction", num(d.view_blocked_fraction)},
      {"view_best_depth", num(d.view_best_depth)},
      {"greedy_progress", num(d.greedy_progress)},
      {"greedy_reach_share", num(d.greedy_reach_share)},
      {"greedy_min_share", num(d.greedy_min_share)},
      {"path_samples", d.path_samples},
  };
}

nlohmann::json difficulty_config_json(const DifficultyConfig& c) {
  return nlohmann::json{
      {"physical_radius_m", c.physical_radius},
      {"grid_cell_m", c.grid_cell},
      {"sample_spacing_m", c.sample_spacing},
      {"clearance_step_m", c.clearance_step},
      {"rays", c.rays},
      {"range_m", c.range},
      {"dispersion_range_m", c.dispersion_range},
      {"view",
       {{"tan_half_h", c.view.tan_half_h},
        {"tan_half_v", c.view.tan_half_v},
        {"margin", c.view.margin},
        {"columns", c.view.columns},
        {"rows", c.view.rows},
        {"radius_m", c.view.radius},
        {"near_m", c.view.near},
        {"depth_m", c.view.depth},
        {"range_m", c.view.range}}},
      {"walk",
       {{"columns", c.walk.columns},
        {"min_end_depth_m", c.walk.min_end_depth},
        {"max_end_depth_m", c.walk.max_end_depth},
        {"step_m", c.walk.step},
        {"goal_tolerance_m", c.walk.goal_tolerance},
        {"step_budget", c.walk.step_budget},
        {"starts", c.walk_starts},
        {"spread_m", c.walk_spread}}},
  };
}

}  // namespace rappids
