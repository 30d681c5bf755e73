#include "scenes/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace rappids {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kContactTolerance = 1e-3;  // [m], see first_contact

void check_point(const Eigen::Vector3d& p) {
  if (!p.allFinite() || std::abs(p.x()) >= 1e12 || std::abs(p.y()) >= 1e12)
    throw std::invalid_argument("GroundTruth: query point must be finite with |x|, |y| < 1e12");
}

void check_cone(const Cone& c, std::size_t k) {
  const double L = (c.b - c.a).norm();
  if (!c.a.allFinite() || !c.b.allFinite() || !(L > 0.0) || !std::isfinite(L) || !(c.ra > 0.0) ||
      !(c.rb > 0.0) || !std::isfinite(c.ra) || !std::isfinite(c.rb))
    throw std::invalid_argument("GroundTruth: SceneGeometry.cones[" + std::to_string(k) +
                                "] is degenerate (need |b - a| > 0, ra > 0, rb > 0, all finite)");
}

void check_sphere(const Sphere& s, std::size_t k) {
  if (!s.center.allFinite() || !(s.radius > 0.0) || !std::isfinite(s.radius))
    throw std::invalid_argument("GroundTruth: SceneGeometry.spheres[" + std::to_string(k) +
                                "] is degenerate (need radius > 0, all finite)");
}

}  // namespace

GroundTruth::GroundTruth(SceneGeometry geometry, double grid_cell) : geometry_(std::move(geometry)) {
  if (!(grid_cell > 0.0) || !std::isfinite(grid_cell))
    throw std::invalid_argument("GroundTruth: grid_cell must be finite and > 0, got " + check::number(grid_cell));
  if (!geometry_.mesh.empty() || !geometry_.mesh.vertices.empty()) {
    for (Eigen::Vector3d& v : geometry_.mesh.vertices) v = v.cast<float>().cast<double>();
    mesh_ = MeshDistance(geometry_.mesh, "SceneGeometry.mesh");
  }
  cones_.reserve(geometry_.cones.size());
  boxes_.reserve(geometry_.cones.size() + geometry_.spheres.size());
  for (std::size_t k = 0; k < geometry_.cones.size(); ++k) {
    check_cone(geometry_.cones[k], k);
    cones_.emplace_back(geometry_.cones[k]);
    boxes_.push_back(cone_aabb(geometry_.cones[k]));
  }
  for (std::size_t k = 0; k < geometry_.spheres.size(); ++k) {
    check_sphere(geometry_.spheres[k], k);
    boxes_.push_back(sphere_aabb(geometry_.spheres[k]));
  }
  std::vector<Box2> boxes2;
  boxes2.reserve(boxes_.size());
  for (const auto& b : boxes_) boxes2.push_back({b.min.head<2>(), b.max.head<2>()});
  // The grid covers the shapes (queries elsewhere search from a virtual cell).
  const Box2 cover = boxes2.empty() ? Box2{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()} : boxes2.front();
  grid_ = XyGrid(boxes2, cover, grid_cell);

  const Ground& g = geometry_.ground;
  if (g.rough) {
    if (g.nx < 2 || g.ny < 2 || g.heights.size() != static_cast<std::size_t>(g.nx) * g.ny || !(g.cell > 0.0))
      throw std::invalid_argument("GroundTruth: rough SceneGeometry.ground needs nx, ny >= 2, cell > 0 and nx*ny heights");
    cell_max_height_.resize(static_cast<std::size_t>(g.nx - 1) * (g.ny - 1));
    for (int j = 0; j + 1 < g.ny; ++j)
      for (int i = 0; i + 1 < g.nx; ++i)
        cell_max_height_[static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx - 1) * j] =
            std::max(std::max(g.vertex_height(i, j), g.vertex_height(i + 1, j)),
                     std::max(g.vertex_height(i, j + 1), g.vertex_height(i + 1, j + 1)));
  }
}

double GroundTruth::ground_distance(const Eigen::Vector3d& p) const {
  const Ground& g = geometry_.ground;
  if (!g.rough) return std::max(p.z() - g.z0, 0.0);
  if (p.z() <= g.height(p.x(), p.y())) return 0.0;
  // Upper bound: the mesh point above/below p's xy clamped onto the grid.
  const double gx_max = g.origin.x() + g.cell * (g.nx - 1), gy_max = g.origin.y() + g.cell * (g.ny - 1);
  const double qx = std::clamp(p.x(), g.origin.x(), gx_max), qy = std::clamp(p.y(), g.origin.y(), gy_max);
  double best = Eigen::Vector3d(p.x() - qx, p.y() - qy, p.z() - g.height(qx, qy)).norm();
  // Only cells whose xy rectangle is within `best` can hold a closer point.
  const auto cell_index = [&](double v, double o, int n) {
    return static_cast<int>(std::clamp(std::floor((v - o) / g.cell), 0.0, n - 2.0));
  };
  const int i0 = cell_index(p.x() - best, g.origin.x(), g.nx), i1 = cell_index(p.x() + best, g.origin.x(), g.nx);
  const int j0 = cell_index(p.y() - best, g.origin.y(), g.ny), j1 = cell_index(p.y() + best, g.origin.y(), g.ny);
  for (int j = j0; j <= j1; ++j) {
    const double y0 = g.origin.y() + g.cell * j;
    const double dy = std::max({y0 - p.y(), p.y() - (y0 + g.cell), 0.0});
    for (int i = i0; i <= i1; ++i) {
      const double x0 = g.origin.x() + g.cell * i;
      const double dx = std::max({x0 - p.x(), p.x() - (x0 + g.cell), 0.0});
      const double dz = std::max(p.z() - cell_max_height_[static_cast<std::size_t>(i) + static_cast<std::size_t>(g.nx - 1) * j], 0.0);
      if (dx * dx + dy * dy + dz * dz >= best * best) continue;  // lower bound of this cell
      const Eigen::Vector3d v00(x0, y0, g.vertex_height(i, j));
      const Eigen::Vector3d v10(x0 + g.cell, y0, g.vertex_height(i + 1, j));
      const Eigen::Vector3d v11(x0 + g.cell, y0 + g.cell, g.vertex_height(i + 1, j + 1));
      const Eigen::Vector3d v01(x0, y0 + g.cell, g.vertex_height(i, j + 1));
      best = std::min(best, point_triangle_distance(p, v00, v10, v11));
      best = std::min(best, point_triangle_distance(p, v00, v11, v01));
    }
  }
  return best;
}

void GroundTruth::nearest_shape(const Eigen::Vector3d& p, NearestSurface& out) const {
  const std::size_t n_cones = cones_.size();
  grid_.search(p.head<2>(), out.distance, [&](std::uint32_t id) {
    if (aabb_distance(boxes_[id], p) >= out.distance) return;
    if (id < n_cones) {
      const double d = cone_distance(cones_[id], p);
      if (d < out.distance) out = {d, SurfaceKind::kCone, id};
    } else {
      const auto k = static_cast<std::uint32_t>(id - n_cones);
      const double d = sphere_distance(geometry_.spheres[k], p);
      if (d < out.distance) out = {d, SurfaceKind::kSphere, k};
    }
  });
  if (mesh_.triangle_count() > 0) {
    const MeshDistance::Nearest m = mesh_.nearest(p, out.distance);
    if (m.triangle != MeshDistance::kNoTriangle) out = {m.distance, SurfaceKind::kMesh, m.triangle};
  }
}

NearestSurface GroundTruth::nearest(const Eigen::Vector3d& p_W) const {
  check_point(p_W);
  NearestSurface out{ground_distance(p_W), SurfaceKind::kGround, 0};
  if (out.distance > 0.0) nearest_shape(p_W, out);
  return out;
}

double GroundTruth::clearance_to_trees(const Eigen::Vector3d& p_W) const {
  check_point(p_W);
  NearestSurface out{kInf, SurfaceKind::kNone, 0};
  nearest_shape(p_W, out);
  return out.distance;
}

double GroundTruth::distance_to_ground(const Eigen::Vector3d& p_W) const {
  check_point(p_W);
  return ground_distance(p_W);
}

std::optional<double> GroundTruth::first_contact(const PathFn& path, double t0, double t1, double max_speed,
                                                 double radius) const {
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t0 <= t1))
    throw std::invalid_argument("first_contact: need finite t0 <= t1");
  if (!(max_speed > 0.0) || !std::isfinite(max_speed))
    throw std::invalid_argument("first_contact: max_speed must be finite and > 0, got " + check::number(max_speed));
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("first_contact: radius must be finite and >= 0, got " + check::number(radius));
  double t = t0;
  for (;;) {
    const double d = clearance(path(t)) - radius;
    if (d < kContactTolerance) return t;
    if (t >= t1) return std::nullopt;
    double next = t + d / max_speed;
    if (!(next > t)) next = std::nextafter(t, kInf);  // t huge relative to the step
    t = std::min(next, t1);
  }
}

std::optional<double> GroundTruth::first_contact_segment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                                         double radius) const {
  const double len = (p1 - p0).norm();
  if (!(len > 0.0)) {  // a point (or NaN, which clearance rejects)
    if (!std::isfinite(len)) check_point(p0.allFinite() ? p1 : p0);
    if (!(radius >= 0.0) || !std::isfinite(radius))
      throw std::invalid_argument("first_contact: radius must be finite and >= 0, got " + check::number(radius));
    return clearance(p0) - radius < kContactTolerance ? std::optional<double>(0.0) : std::nullopt;
  }
  return first_contact([&](double s) -> Eigen::Vector3d { return p0 + s * (p1 - p0); }, 0.0, 1.0, len, radius);
}

}  // namespace rappids
