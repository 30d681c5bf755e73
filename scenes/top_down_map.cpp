#include "scenes/top_down_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "scenes/check.hpp"
#include "scenes/mesh_check.hpp"
#include "scenes/png_io.hpp"

namespace rappids {
namespace {

std::uint8_t lerp(std::uint8_t a, std::uint8_t b, double t) {
  return static_cast<std::uint8_t>(std::lround(a + (b - a) * std::clamp(t, 0.0, 1.0)));
}

/// Calls f(col, row) for the pixels whose centres lie in the world box [lo, hi].
template <class F>
void for_pixels_in(const TopDownMap& map, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) {
  const Eigen::Vector2d p0 = map.to_pixel({lo.x(), hi.y()}), p1 = map.to_pixel({hi.x(), lo.y()});
  const auto index = [](double v, int n) { return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(n))); };
  const int c0 = std::max(0, index(std::ceil(p0.x() - 0.5), map.image.width));
  const int c1 = std::min(map.image.width - 1, index(std::floor(p1.x() - 0.5), map.image.width));
  const int r0 = std::max(0, index(std::ceil(p0.y() - 0.5), map.image.height));
  const int r1 = std::min(map.image.height - 1, index(std::floor(p1.y() - 0.5), map.image.height));
  for (int row = r0; row <= r1; ++row)
    for (int col = c0; col <= c1; ++col) f(col, row);
}

/// Is q in the union over t in [0, 1] of the discs centred at a2 + t e with
/// radius ra + t (rb - ra)? Minimises the convex |w - t e| - r(t) in closed form.
bool in_cone_footprint(const Eigen::Vector2d& q, const Cone& c) {
  const Eigen::Vector2d a2 = c.a.head<2>(), e = c.b.head<2>() - a2, w = q - a2;
  const double dr = c.rb - c.ra;
  const auto f = [&](double t) { return (w - t * e).norm() - (c.ra + t * dr); };
  double best = std::min(f(0.0), f(1.0));
  const double e2 = e.squaredNorm(), el = std::sqrt(e2);
  if (el > std::abs(dr) && e2 > 0.0) {
    const double tp = w.dot(e) / e2;
    const double h = (w - tp * e).norm();
    const double t = std::clamp(tp + dr * h / (el * std::sqrt(e2 - dr * dr)), 0.0, 1.0);
    best = std::min(best, f(t));
  }
  return best <= 0.0;
}

void draw_cone(TopDownMap& map, const Cone& c, Rgb colour) {
  const double r = std::max(c.ra, c.rb);
  const Eigen::Vector2d lo = c.a.head<2>().cwiseMin(c.b.head<2>()).array() - r;
  const Eigen::Vector2d hi = c.a.head<2>().cwiseMax(c.b.head<2>()).array() + r;
  for_pixels_in(map, lo, hi, [&](int col, int row) {
    if (in_cone_footprint(map.pixel_centre(col, row), c)) map.image.set(col, row, colour);
  });
}

void draw_world_disc(TopDownMap& map, const Eigen::Vector2d& centre, double radius, Rgb colour) {
  for_pixels_in(map, centre.array() - radius, centre.array() + radius, [&](int col, int row) {
    if ((map.pixel_centre(col, row) - centre).norm() <= radius) map.image.set(col, row, colour);
  });
}

/// The polygon of triangle (a, b, c) with z >= z0 (keep_above) or z <= z0
/// (Sutherland-Hodgman against one plane).
std::vector<Eigen::Vector3d> clip_z(const std::vector<Eigen::Vector3d>& poly, double z0, bool keep_above) {
  std::vector<Eigen::Vector3d> out;
  const auto inside = [&](const Eigen::Vector3d& p) { return keep_above ? p.z() >= z0 : p.z() <= z0; };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& p = poly[i];
    const Eigen::Vector3d& q = poly[(i + 1) % poly.size()];
    const bool pin = inside(p), qin = inside(q);
    if (pin) out.push_back(p);
    if (pin != qin) {  // the edge crosses z0 (p.z != q.z here)
      const double t = (z0 - p.z()) / (q.z() - p.z());
      Eigen::Vector3d x = p + t * (q - p);
      x.z() = z0;
      out.push_back(x);
    }
  }
  return out;
}

/// Separating-axis test of a convex xy polygon (possibly a segment or a
/// point) against the closed box [lo, hi].
bool convex_meets_box(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  Eigen::Vector2d pmin = poly[0], pmax = poly[0];
  for (const auto& p : poly) {
    pmin = pmin.cwiseMin(p);
    pmax = pmax.cwiseMax(p);
  }
  if (pmin.x() > hi.x() || pmax.x() < lo.x() || pmin.y() > hi.y() || pmax.y() < lo.y()) return false;
  const std::array<Eigen::Vector2d, 4> corners = {lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())};
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % poly.size()] - poly[i];
    if (e.x() == 0.0 && e.y() == 0.0) continue;
    const Eigen::Vector2d n(-e.y(), e.x());
    double a0 = n.dot(poly[0]), a1 = a0;
    for (const auto& p : poly) {
      a0 = std::min(a0, n.dot(p));
      a1 = std::max(a1, n.dot(p));
    }
    double b0 = n.dot(corners[0]), b1 = b0;
    for (const auto& c : corners) {
      b0 = std::min(b0, n.dot(c));
      b1 = std::max(b1, n.dot(c));
    }
    if (a0 > b1 || a1 < b0) return false;
  }
  return true;
}

/// The xy projection of triangle (a, b, c) clipped to the slab [z_lo, z_hi]; empty if none of it is inside.
std::vector<Eigen::Vector2d> slab_footprint(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            const Eigen::Vector3d& c, double z_lo, double z_hi) {
  std::vector<Eigen::Vector3d> poly = clip_z(clip_z({a, b, c}, z_lo, true), z_hi, false);
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(poly.size());
  for (const auto& p : poly) xy.push_back(p.head<2>());
  return xy;
}

/// Paints every pixel whose square the footprint meets (kMeshOther pixels
/// may be repainted kMesh; kMesh ones stay).
void draw_footprint(TopDownMap& map, const std::vector<Eigen::Vector2d>& poly, Rgb colour) {
  if (poly.empty()) return;
  Eigen::Vector2d pmin = poly[0], pmax = poly[0];
  for (const auto& p : poly) {
    pmin = pmin.cwiseMin(p);
    pmax = pmax.cwiseMax(p);
  }
  const Eigen::Vector2d p0 = map.to_pixel({pmin.x(), pmax.y()}), p1 = map.to_pixel({pmax.x(), pmin.y()});
  const auto index = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v), -2.0, static_cast<double>(n) + 1)); };
  // One pixel more on each side than the box's floor: the test below decides (touching counts).
  const int c0 = std::max(0, index(p0.x(), map.image.width) - 1);
  const int c1 = std::min(map.image.width - 1, index(p1.x(), map.image.width) + 1);
  const int r0 = std::max(0, index(p0.y(), map.image.height) - 1);
  const int r1 = std::min(map.image.height - 1, index(p1.y(), map.image.height) + 1);
  for (int row = r0; row <= r1; ++row)
    for (int col = c0; col <= c1; ++col) {
      if (colour == MapColours::kMeshOther && map.image.at(col, row) == MapColours::kMesh) continue;
      const auto [lo, hi] = map.pixel_cell(col, row);
      if (convex_meets_box(poly, lo, hi)) map.image.set(col, row, colour);
    }
}

/// Pixels whose centre, at the band's middle height, is inside a closed
/// component of the mesh: the winding number of an upward ray (each
/// triangle of a closed component whose projection holds the centre and
/// whose plane is above it counts +1 facing up, -1 facing down, the sign
/// flipped for an inside-out component) is positive. Those columns are solid
/// through the band although no triangle of the band reaches them (a tall
/// pillar's inside).
void fill_solid_columns(TopDownMap& map, const TriangleMesh& mesh) {
  const MeshTopology topo = check_mesh(mesh, "top-down map mesh");
  const double z_mid = 0.5 * (map.band_z_lo + map.band_z_hi);
  std::vector<int> winding(static_cast<std::size_t>(map.image.width) * map.image.height, 0);
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const int orientation = topo.component_orientation[topo.component[k]];
    if (orientation == 0) continue;  // an open surface bounds no solid
    const auto& t = mesh.triangles[k];
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Eigen::Vector2d ab = (b - a).head<2>(), ac = (c - a).head<2>();
    const double area2 = ab.x() * ac.y() - ab.y() * ac.x();
    if (area2 == 0.0) continue;  // vertical: the ray runs along it
    const int sign = (area2 > 0.0 ? 1 : -1) * orientation;
    const Eigen::Vector2d lo = a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>());
    const Eigen::Vector2d hi = a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>());
    for_pixels_in(map, lo, hi, [&](int col, int row) {
      const Eigen::Vector2d q = map.pixel_centre(col, row) - a.head<2>();
      const double u = (q.x() * ac.y() - q.y() * ac.x()) / area2, v = (ab.x() * q.y() - ab.y() * q.x()) / area2;
      if (u < 0.0 || v < 0.0 || u + v > 1.0) return;
      if (a.z() + u * (b.z() - a.z()) + v * (c.z() - a.z()) <= z_mid) return;
      winding[static_cast<std::size_t>(row) * map.image.width + col] += sign;
    });
  }
  for (int row = 0; row < map.image.height; ++row)
    for (int col = 0; col < map.image.width; ++col)
      if (winding[static_cast<std::size_t>(row) * map.image.width + col] > 0) map.image.set(col, row, MapColours::kMesh);
}

void draw_mesh(TopDownMap& map, const TriangleMesh& mesh) {
  if (mesh.empty()) return;
  constexpr double kAll = std::numeric_limits<double>::infinity();
  for (const bool in_band : {false, true}) {
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      if (in_band) draw_footprint(map, slab_footprint(a, b, c, map.band_z_lo, map.band_z_hi), MapColours::kMesh);
      else draw_footprint(map, slab_footprint(a, b, c, -kAll, kAll), MapColours::kMeshOther);
    }
  }
  fill_solid_columns(map, mesh);
}

}  // namespace

bool triangle_slab_meets_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                             double z_lo, double z_hi, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const std::vector<Eigen::Vector2d> poly = slab_footprint(a, b, c, z_lo, z_hi);
  return !poly.empty() && convex_meets_box(poly, lo, hi);
}

RgbImage::RgbImage(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

Rgb RgbImage::at(int col, int row) const {
  const std::size_t i = (static_cast<std::size_t>(row) * width + col) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void RgbImage::set(int col, int row, Rgb c) {
  const std::size_t i = (static_cast<std::size_t>(row) * width + col) * 3;
  rgb[i] = c.r;
  rgb[i + 1] = c.g;
  rgb[i + 2] = c.b;
}

void TopDownMapOptions::validate() const {
  check::positive("TopDownMapOptions.pixels_per_metre", pixels_per_metre);
  check::non_negative("TopDownMapOptions.margin", margin);
  check::non_negative("TopDownMapOptions.clearing_radius", clearing_radius);
  check::non_negative("TopDownMapOptions.band_margin", band_margin);
}

TopDownMap top_down_map(const Forest& forest, const TopDownMapOptions& options,
                        const std::vector<Eigen::Vector3d>& path) {
  options.validate();
  const Eigen::Vector2d lo = forest.mission.area_min.array() - options.margin;
  const Eigen::Vector2d hi = forest.mission.area_max.array() + options.margin;
  const double ppm = options.pixels_per_metre;
  const double w = std::ceil((hi.x() - lo.x()) * ppm), h = std::ceil((hi.y() - lo.y()) * ppm);
  check::require(w >= 1.0 && h >= 1.0 && w * h <= 1e8, "TopDownMapOptions.pixels_per_metre",
                 "must give a map of 1 to 1e8 pixels (it would have " + check::number(w) + " x " + check::number(h) +
                     ")",
                 ppm);
  TopDownMap map;
  map.pixels_per_metre = ppm;
  map.top_left = Eigen::Vector2d(lo.x(), hi.y());
  map.image = RgbImage(static_cast<int>(w), static_cast<int>(h), MapColours::kOutside);
  map.band_z_lo = std::min(forest.mission.start.z(), forest.mission.goal.z()) - options.band_margin;
  map.band_z_hi = std::max(forest.mission.start.z(), forest.mission.goal.z()) + options.band_margin;

  // Ground inside the area; rough ground shaded by height (darker = lower).
  const Ground& g = forest.geometry.ground;
  const double g_lo = g.min_height(), g_span = std::max(g.max_height() - g_lo, 1e-9);
  for_pixels_in(map, forest.mission.area_min, forest.mission.area_max, [&](int col, int row) {
    Rgb c = MapColours::kGround;
    if (g.rough) {
      const Eigen::Vector2d xy = map.pixel_centre(col, row);
      const double t = 0.75 + 0.25 * (g.height(xy.x(), xy.y()) - g_lo) / g_span;
      c = {lerp(0, c.r, t), lerp(0, c.g, t), lerp(0, c.b, t)};
    }
    map.image.set(col, row, c);
  });
  // Area outline, one pixel wide.
  {
    const Eigen::Vector2d p0 = map.to_pixel({forest.mission.area_min.x(), forest.mission.area_max.y()});
    const Eigen::Vector2d p1 = map.to_pixel({forest.mission.area_max.x(), forest.mission.area_min.y()});
    const int c0 = std::clamp(static_cast<int>(std::lround(p0.x())), 0, map.image.width - 1);
    const int c1 = std::clamp(static_cast<int>(std::lround(p1.x())) - 1, 0, map.image.width - 1);
    const int r0 = std::clamp(static_cast<int>(std::lround(p0.y())), 0, map.image.height - 1);
    const int r1 = std::clamp(static_cast<int>(std::lround(p1.y())) - 1, 0, map.image.height - 1);
    for (int col = c0; col <= c1; ++col) { map.image.set(col, r0, MapColours::kOutline); map.image.set(col, r1, MapColours::kOutline); }
    for (int row = r0; row <= r1; ++row) { map.image.set(c0, row, MapColours::kOutline); map.image.set(c1, row, MapColours::kOutline); }
  }
  if (options.show_clearings && options.clearing_radius > 0.0) {
    draw_world_disc(map, forest.mission.start.head<2>(), options.clearing_radius, MapColours::kClearing);
    draw_world_disc(map, forest.mission.goal.head<2>(), options.clearing_radius, MapColours::kClearing);
  }
  draw_mesh(map, forest.geometry.mesh);
  for (const auto& s : forest.geometry.spheres) draw_world_disc(map, s.center.head<2>(), s.radius, MapColours::kBush);
  // Branches under trunks: every cone that is not the first of its tree.
  std::vector<bool> is_trunk(forest.geometry.cones.size(), false);
  for (const auto& t : forest.trees)
    if (t.cone_count > 0 && t.first_cone < is_trunk.size()) is_trunk[t.first_cone] = true;
  for (std::size_t k = 0; k < forest.geometry.cones.size(); ++k)
    if (!is_trunk[k]) draw_cone(map, forest.geometry.cones[k], MapColours::kBranch);
  for (std::size_t k = 0; k < forest.geometry.cones.size(); ++k)
    if (is_trunk[k]) draw_cone(map, forest.geometry.cones[k], MapColours::kTrunk);
  if (!path.empty()) draw_path(map, path);
  const double marker_px = std::max(3.0, 0.3 * ppm);  // markers on top of the path
  draw_disc(map, forest.mission.start.head<2>(), marker_px, MapColours::kStart);
  draw_disc(map, forest.mission.goal.head<2>(), marker_px, MapColours::kGoal);
  return map;
}

void draw_disc(TopDownMap& map, const Eigen::Vector2d& xy, double radius_px, Rgb colour) {
  draw_world_disc(map, xy, radius_px / map.pixels_per_metre, colour);
}

void draw_path(TopDownMap& map, const std::vector<Eigen::Vector3d>& path, Rgb colour, double width_px) {
  const double r = 0.5 * std::max(width_px, 1.0) / map.pixels_per_metre;  // [m]
  if (path.size() == 1) draw_world_disc(map, path[0].head<2>(), r, colour);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Eigen::Vector2d a = path[k - 1].head<2>(), b = path[k].head<2>();
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    for_pixels_in(map, a.cwiseMin(b).array() - r, a.cwiseMax(b).array() + r, [&](int col, int row) {
      const Eigen::Vector2d q = map.pixel_centre(col, row);
      const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + t * ab - q).norm() <= r) map.image.set(col, row, colour);
    });
  }
}

void write_map_png(const TopDownMap& map, const std::string& path) {
  write_png_rgb8(path, map.image.width, map.image.height, map.image.rgb.data());
}

}  // namespace rappids
