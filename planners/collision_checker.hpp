#pragma once
// The pyramid collision checker (Bucki, Lee, Mueller, RA-L 2020), in the
// camera frame C; trajectories start at the camera origin.
//
// A trajectory is called collision free only if every part of it with depth
// z >= min_check_distance lies inside pyramids of free space: then it stays
// in the field of view there and at least planning_radius away from every
// observed depth point and from the space those points occlude. Parts closer
// than min_check_distance (in z-depth) are not checked. The check is
// conservative: it may call a free trajectory in collision, never the reverse.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "planners/cost_counts.hpp"
#include "planners/pyramid.hpp"
#include "planners/trajectory.hpp"
#include "scenes/camera_model.hpp"
#include "scenes/fields.hpp"

namespace rappids {

/// NoReturnPolicy's names in suite files and run.json.
inline constexpr fields::Named<NoReturnPolicy> kNoReturnPolicyNames[] = {
    {NoReturnPolicy::kFreeToMaxRange, "free-to-max-range"}, {NoReturnPolicy::kOccupiedAtMinRange, "occupied-at-min-range"}};

struct CollisionCheckerConfig {
  double planning_radius = 0.6;     ///< [m] vehicle radius used for planning (the paper: 0.6)
  double min_check_distance = 1.0;  ///< [m] z-depth below which the trajectory is not checked
  /// How pixels without return (value 0) count. Default: sky (free), as the
  /// original RAPPIDS code, which ignores them.
  NoReturnPolicy no_return = NoReturnPolicy::kFreeToMaxRange;
  int max_pyramids = -1;              ///< pyramids per frame; -1: no limit
  /// Wall time per frame for making pyramids [s]; -1: no limit. Setting it
  /// makes results depend on timing (not deterministic).
  double pyramid_time_budget_s = -1.0;
  /// A point must lie this far inside a pyramid's pixel rectangle to use the
  /// pyramid [px] (the original: 2); this also keeps a trajectory that left
  /// a pyramid from looking it up again.
  double pixel_buffer = 2.0;
  /// Lateral clearance kept from the border of the field of view at
  /// min_check_distance [m]: pyramids stay ceil(f * fov_clearance /
  /// min_check_distance) pixels inside the image. 0: pyramids may reach the
  /// image border (the trajectory stays inside the FOV). The original used
  /// its physical vehicle radius here.
  double fov_clearance = 0.0;
  /// Pyramids one trajectory may step through before it is called in
  /// collision (guards against endless zig-zags along pyramid faces).
  int max_steps = 64;
  /// A new pyramid whose pixel rectangle lies at least this share inside an
  /// existing one with a base at least as deep is not kept (the lookup that
  /// asked for it fails): it would spend a pyramid on a sliver. > 1 (the
  /// default): keep every pyramid. Measured (check --tests far, 12 frames):
  /// 0.95 lowers FAR at cap 8 by < 0.01 but raises it unlimited by 0.02-0.035.
  double near_duplicate_share = 2.0;

  /// What each field must be: the one list validate(), the suite parser
  /// (`planner` section) and run.json (`planner.collision`) use
  /// (scenes/fields.hpp). The last three were never in run.json: they are
  /// written only when set.
  static constexpr auto field_table() {
    using C = CollisionCheckerConfig;
    using namespace fields;
    return std::array{
        number("planning_radius", &C::planning_radius, positive(), "m"),
        number("min_check_distance", &C::min_check_distance, positive(), "m"),
        choice<&C::no_return>("no_return", kNoReturnPolicyNames),
        integer("max_pyramids", &C::max_pyramids, closed(1, 1'000'000).or_off()),
        // Not in suite files: it makes results depend on timing.
        number("pyramid_time_budget_s", &C::pyramid_time_budget_s, positive().or_off(), "s").not_in_suites(),
        number("pixel_buffer", &C::pixel_buffer, closed_open(0, 1e4), "px"),
        number("fov_clearance", &C::fov_clearance, non_negative(), "m").written_unless_default(),
        integer("max_steps", &C::max_steps, positive()).not_in_suites().written_unless_default(),
        number("near_duplicate_share", &C::near_duplicate_share, open(0, 1e9)).not_in_suites().written_unless_default(),
    };
  }
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
  InflationParams inflation_params() const;
};

class PyramidCollisionChecker {
 public:
  struct Stats {
    int pyramids_built = 0;        ///< pyramids made this frame
    int inflation_failures = 0;    ///< inflations that found no pyramid
    int near_duplicates = 0;       ///< pyramids made but not kept (near_duplicate_share)
    double inflation_time_s = 0;   ///< wall time spent inflating this frame
    long checks = 0;               ///< trajectories checked this frame
  };

  explicit PyramidCollisionChecker(const CollisionCheckerConfig& config = {});

  const CollisionCheckerConfig& config() const { return cfg_; }

  /// New frame: forgets all pyramids. `depth` must outlive the checks.
  void reset(const DepthImage& depth, const PinholeIntrinsics& K);

  /// Requires traj_C to start at the origin (throws std::invalid_argument
  /// otherwise). Allocates only when the frame's store outgrows what earlier
  /// frames left (its capacity is kept across frames).
  bool is_collision_free(const Trajectory& traj_C);

  /// An existing pyramid other than `exclude` containing p_C (pixel_buffer
  /// inside, base deeper), largest first, or nullptr. Every pyramid made
  /// this frame is stored and found (no per-cell or per-frame limit).
  /// Pointers stay valid until the next pyramid is made or reset().
  const Pyramid* find_pyramid(const Eigen::Vector3d& p_C, const Pyramid* exclude = nullptr) const;
  /// find_pyramid, else inflates (and stores) a new one if the caps allow;
  /// nullptr if there is none.
  const Pyramid* find_or_inflate(const Eigen::Vector3d& p_C, const Pyramid* exclude = nullptr);

  /// When disabled, no new pyramids are made (as if the cap were reached);
  /// for measuring checks against a frame's existing pyramids. reset()
  /// enables it again.
  void set_inflation_enabled(bool enabled) { inflation_enabled_ = enabled; }

  const std::vector<Pyramid>& pyramids() const { return pyramids_; }
  const Stats& stats() const { return stats_; }
  /// Operations since reset(): the collision and inflation kinds of CostKind.
  PlanCostCounts counts() const { return counts_ + inflater_.counts(); }

 private:
  static constexpr int kCell = 16;     // index cell size [px]
  void index_pyramid(int idx);
  // Index-based forms of the lookups (-1: none), so that references survive
  // the store growing.
  int find_index(const Eigen::Vector3d& p_C, int exclude) const;
  int find_or_inflate_index(const Eigen::Vector3d& p_C, int exclude);
  int index_of(const Pyramid* p) const {
    return p != nullptr && p >= pyramids_.data() && p < pyramids_.data() + pyramids_.size()
               ? static_cast<int>(p - pyramids_.data())
               : -1;
  }

  CollisionCheckerConfig cfg_;
  PyramidInflater inflater_;
  PinholeIntrinsics K_;
  bool ready_ = false;
  bool inflation_enabled_ = true;
  std::vector<Pyramid> pyramids_;
  int cw_ = 0, ch_ = 0;                // index cells
  // Per cell, the pyramids that can hold a point of it, largest volume
  // first. Lists keep their capacity across frames.
  std::vector<std::vector<std::uint32_t>> cells_;
  Stats stats_;
  // Counted in the const lookups too (they do the work being modelled).
  mutable PlanCostCounts counts_;
};

}  // namespace rappids
