#include "planners/collision_checker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "planners/depth_monotonic.hpp"
#include "scenes/check.hpp"

namespace rappids {

void CollisionCheckerConfig::validate() const { fields::validate(*this, "CollisionCheckerConfig"); }

InflationParams CollisionCheckerConfig::inflation_params() const {
  InflationParams p;
  p.radius = planning_radius;
  p.min_check_distance = min_check_distance;
  p.pixel_buffer = pixel_buffer;
  p.fov_clearance = fov_clearance;
  p.no_return = no_return;
  return p;
}

PyramidCollisionChecker::PyramidCollisionChecker(const CollisionCheckerConfig& config)
    : cfg_(config), inflater_((config.validate(), config.inflation_params())) {
  pyramids_.reserve(256);
}

void PyramidCollisionChecker::reset(const DepthImage& depth, const PinholeIntrinsics& K) {
  inflater_.reset(depth, K);
  K_ = K;
  pyramids_.clear();
  cw_ = (K.width + kCell - 1) / kCell;
  ch_ = (K.height + kCell - 1) / kCell;
  cells_.resize(static_cast<std::size_t>(cw_) * ch_);
  for (auto& c : cells_) c.clear();
  stats_ = Stats{};
  counts_ = PlanCostCounts{};
  ready_ = true;
  inflation_enabled_ = true;
}

void PyramidCollisionChecker::index_pyramid(int idx) {
  const Pyramid& p = pyramids_[idx];
  const double buf = cfg_.pixel_buffer;
  // Cells that can hold a point strictly inside the buffered rectangle.
  const int cx0 = std::max(0, static_cast<int>(std::floor((p.left + buf) / kCell)));
  const int cx1 = std::min(cw_ - 1, static_cast<int>(std::floor((p.right - buf) / kCell)));
  const int cy0 = std::max(0, static_cast<int>(std::floor((p.top + buf) / kCell)));
  const int cy1 = std::min(ch_ - 1, static_cast<int>(std::floor((p.bottom - buf) / kCell)));
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      std::vector<std::uint32_t>& items = cells_[static_cast<std::size_t>(cy) * cw_ + cx];
      // Ordered by volume, largest first (ties: the older first).
      auto at = items.end();
      while (at != items.begin() && pyramids_[*(at - 1)].volume < p.volume) --at;
      items.insert(at, static_cast<std::uint32_t>(idx));
    }
  }
}

int PyramidCollisionChecker::find_index(const Eigen::Vector3d& p_C, int exclude) const {
  const double z = p_C.z();
  if (!(z > 0.0)) return -1;
  const double u = K_.fx * p_C.x() / z + K_.cx, v = K_.fy * p_C.y() / z + K_.cy;
  if (!(u >= 0.0 && u < K_.width && v >= 0.0 && v < K_.height)) return -1;
  const std::size_t cell =
      static_cast<std::size_t>(static_cast<int>(v) / kCell) * cw_ + static_cast<int>(u) / kCell;
  for (const std::uint32_t i : cells_[cell]) {
    ++counts_[CostKind::kPyramidLookupItem];
    const int idx = static_cast<int>(i);
    if (idx != exclude && pyramids_[i].contains_pixel(u, v, z, cfg_.pixel_buffer)) return idx;
  }
  return -1;
}

int PyramidCollisionChecker::find_or_inflate_index(const Eigen::Vector3d& p_C, int exclude) {
  const int found = find_index(p_C, exclude);
  if (found >= 0) return found;
  if (!inflation_enabled_) return -1;
  if (cfg_.max_pyramids > 0 && stats_.pyramids_built >= cfg_.max_pyramids) return -1;
  if (cfg_.pyramid_time_budget_s > 0.0 && stats_.inflation_time_s >= cfg_.pyramid_time_budget_s) return -1;
  const auto t0 = std::chrono::steady_clock::now();
  Pyramid made;
  const bool ok = inflater_.inflate(p_C, made);
  stats_.inflation_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!ok) {
    ++stats_.inflation_failures;
    return -1;
  }
  if (cfg_.near_duplicate_share <= 1.0) {
    const double need = cfg_.near_duplicate_share * (made.right - made.left) * (made.bottom - made.top);
    for (const Pyramid& q : pyramids_) {
      const int w = std::min(made.right, q.right) - std::max(made.left, q.left);
      const int h = std::min(made.bottom, q.bottom) - std::max(made.top, q.top);
      if (q.depth >= made.depth && w > 0 && h > 0 && static_cast<double>(w) * h >= need) {
        ++stats_.near_duplicates;
        return -1;
      }
    }
  }
  ++stats_.pyramids_built;
  pyramids_.push_back(made);
  const int idx = static_cast<int>(pyramids_.size()) - 1;
  index_pyramid(idx);
  return idx;
}

const Pyramid* PyramidCollisionChecker::find_pyramid(const Eigen::Vector3d& p_C, const Pyramid* exclude) const {
  const int i = find_index(p_C, index_of(exclude));
  return i < 0 ? nullptr : &pyramids_[static_cast<std::size_t>(i)];
}

const Pyramid* PyramidCollisionChecker::find_or_inflate(const Eigen::Vector3d& p_C, const Pyramid* exclude) {
  const int i = find_or_inflate_index(p_C, index_of(exclude));
  return i < 0 ? nullptr : &pyramids_[static_cast<std::size_t>(i)];
}

// Each depth-monotonic section is walked from its deepest end: the deepest
// remaining point selects (or makes) a pyramid whose base is deeper, so the
// whole remaining section satisfies the base plane; the lateral faces are
// then certified from that end (Bernstein form of n . s(t) / t, see
// certified_inside_prefix), which yields a lower bound of the first exit
// time, robust to tangent and clustered roots where a closed-form quartic
// root could be lost. The part beyond the exit is checked the same way
// against another pyramid (not the one just left).
bool PyramidCollisionChecker::is_collision_free(const Trajectory& traj_C) {
  if (!ready_) throw std::logic_error("PyramidCollisionChecker::is_collision_free before reset");
  if (traj_C.coeffs(0)[0] != 0.0 || traj_C.coeffs(1)[0] != 0.0 || traj_C.coeffs(2)[0] != 0.0)
    throw std::invalid_argument("PyramidCollisionChecker: trajectory must start at the camera origin");
  ++stats_.checks;
  ++counts_[CostKind::kCollisionCheck];
  std::array<double, 6> breaks;
  const int nb = depth_monotonic_breaks(traj_C, breaks);
  const auto& cz = traj_C.coeffs(2);
  auto z_at = [&cz](double t) {
    return t * (cz[1] + t * (cz[2] + t * (cz[3] + t * (cz[4] + t * cz[5]))));
  };
  const double m = cfg_.min_check_distance;
  int steps = 0;
  // Latest section first: that is where trajectories usually meet obstacles.
  for (int i = nb - 2; i >= 0; --i) {
    const double ta = breaks[i], tb = breaks[i + 1];
    const double za = z_at(ta), zb = z_at(tb);
    if (za < m && zb < m) continue;
    ++counts_[CostKind::kCollisionSection];
    SectionCurve curve = zb >= za ? SectionCurve::make(traj_C, tb, ta) : SectionCurve::make(traj_C, ta, tb);
    int last = -1;  // the pyramid the remainder just left
    while (true) {
      // Deepest remaining point: s = t q(t) at lambda = 0.
      const double t = curve.t_from;
      const Eigen::Vector3d deep(t * curve.b[0][0], t * curve.b[1][0], t * curve.b[2][0]);
      if (deep.z() < m) break;  // the rest is shallower: not checked
      if (++steps > cfg_.max_steps) return false;
      ++counts_[CostKind::kCollisionStep];
      const int p = find_or_inflate_index(deep, last);
      if (p < 0) return false;
      const double lambda = certified_inside_prefix(curve, pyramids_[static_cast<std::size_t>(p)].normals);
      if (lambda >= 1.0) break;
      if (!(lambda > 0.0)) return false;
      curve.keep_after(lambda);
      last = p;
    }
  }
  return true;
}

}  // namespace rappids
