#pragma once
// A uniform 2-D grid over xy holding ids of objects by their xy bounding
// boxes (an object is listed in every cell its box overlaps), and a
// nearest-object search in square rings of cells outward from the query.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

namespace rappids {

/// Axis-aligned rectangle in xy.
struct Box2 {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
};

class XyGrid {
 public:
  XyGrid() = default;

  /// Grid of square cells of side `cell` [m] covering the union of `boxes`
  /// and `cover` (so that queries over an area land inside it); box k gets
  /// id k. Requires cell > 0.
  XyGrid(const std::vector<Box2>& boxes, const Box2& cover, double cell) : cell_(cell) {
    if (!(cell > 0.0) || !std::isfinite(cell)) throw std::invalid_argument("XyGrid: cell must be > 0");
    Eigen::Vector2d lo = cover.min, hi = cover.max;
    for (const auto& b : boxes) { lo = lo.cwiseMin(b.min); hi = hi.cwiseMax(b.max); }
    origin_ = lo;
    nx_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((hi.x() - lo.x()) / cell)));
    ny_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((hi.y() - lo.y()) / cell)));
    if (nx_ * ny_ > (std::int64_t{1} << 28)) throw std::invalid_argument("XyGrid: too many cells; increase the cell size");
    // Counting sort into compressed rows: offsets_[c] .. offsets_[c+1] are cell c's ids.
    offsets_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
    for_each_cell_of(boxes, [&](std::size_t c, std::uint32_t) { ++offsets_[c + 1]; });
    for (std::size_t c = 1; c < offsets_.size(); ++c) offsets_[c] += offsets_[c - 1];
    ids_.resize(offsets_.back());
    std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    for_each_cell_of(boxes, [&](std::size_t c, std::uint32_t id) { ids_[fill[c]++] = id; });
  }

  double cell() const { return cell_; }
  std::int64_t nx() const { return nx_; }
  std::int64_t ny() const { return ny_; }
  const Eigen::Vector2d& origin() const { return origin_; }

  /// Calls visit(id) for the ids of the cells in rings of growing Chebyshev
  /// radius around p's cell, stopping once no cell of the next ring can be
  /// closer (in xy) than `best`; visit may lower `best` (it is re-read
  /// after every ring). An id may be visited more than once (it is in
  /// several cells). p must be finite with |x|, |y| < 1e12.
  template <class Visit>
  void search(const Eigen::Vector2d& p, const double& best, Visit&& visit) const {
    if (ids_.empty()) return;
    const double gx = (p.x() - origin_.x()) / cell_, gy = (p.y() - origin_.y()) / cell_;
    const double fx = std::floor(gx), fy = std::floor(gy);
    const auto ci = static_cast<std::int64_t>(fx), cj = static_cast<std::int64_t>(fy);
    // Distance from p to the border of its own (possibly virtual) cell.
    const double m = cell_ * std::min(std::min(gx - fx, 1.0 - (gx - fx)), std::min(gy - fy, 1.0 - (gy - fy)));
    const std::int64_t k_start = std::max({std::int64_t{0}, -ci, ci - (nx_ - 1), -cj, cj - (ny_ - 1)});
    const std::int64_t k_end = std::max({ci, nx_ - 1 - ci, cj, ny_ - 1 - cj});
    for (std::int64_t k = k_start; k <= k_end; ++k) {
      // Every cell at Chebyshev radius k >= 1 is at least (k-1) cells + m away.
      if (k > 0 && static_cast<double>(k - 1) * cell_ + m >= best) break;
      const std::int64_t j0 = std::max<std::int64_t>(cj - k, 0), j1 = std::min(cj + k, ny_ - 1);
      for (std::int64_t j = j0; j <= j1; ++j) {
        if (j == cj - k || j == cj + k) {
          const std::int64_t i0 = std::max<std::int64_t>(ci - k, 0), i1 = std::min(ci + k, nx_ - 1);
          for (std::int64_t i = i0; i <= i1; ++i) visit_cell(i, j, visit);
        } else {
          if (ci - k >= 0 && ci - k < nx_) visit_cell(ci - k, j, visit);
          if (k > 0 && ci + k >= 0 && ci + k < nx_) visit_cell(ci + k, j, visit);
        }
      }
    }
  }

 private:
  template <class Visit>
  void visit_cell(std::int64_t i, std::int64_t j, Visit& visit) const {
    const auto c = static_cast<std::size_t>(i + nx_ * j);
    for (std::uint32_t n = offsets_[c]; n < offsets_[c + 1]; ++n) visit(ids_[n]);
  }

  template <class F>
  void for_each_cell_of(const std::vector<Box2>& boxes, F&& f) const {
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const auto clampi = [](double v, std::int64_t n) {
        return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(v)), 0, n - 1);
      };
      const std::int64_t i0 = clampi((boxes[k].min.x() - origin_.x()) / cell_, nx_);
      const std::int64_t i1 = clampi((boxes[k].max.x() - origin_.x()) / cell_, nx_);
      const std::int64_t j0 = clampi((boxes[k].min.y() - origin_.y()) / cell_, ny_);
      const std::int64_t j1 = clampi((boxes[k].max.y() - origin_.y()) / cell_, ny_);
      for (std::int64_t j = j0; j <= j1; ++j)
        for (std::int64_t i = i0; i <= i1; ++i) f(static_cast<std::size_t>(i + nx_ * j), static_cast<std::uint32_t>(k));
    }
  }

  double cell_ = 1.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> ids_;
};

}  // namespace rappids
