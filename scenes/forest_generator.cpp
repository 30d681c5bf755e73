#include "scenes/forest_generator.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scenes/random.hpp"

namespace rappids {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kGroundWaves = 16;

double draw(Rng& rng, const Interval& r) { return rng.uniform(r.min, r.max); }

int draw(Rng& rng, const IntInterval& r) {
  return r.min + static_cast<int>(rng.below(static_cast<std::uint64_t>(r.max - r.min) + 1));
}

/// Distance in xy from point c to the segment a-b.
double xy_segment_distance(const Eigen::Vector2d& c, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

bool enters_clearing(const Cone& cone, const Eigen::Vector2d& centre, double clearing_radius) {
  return xy_segment_distance(centre, cone.a.head<2>(), cone.b.head<2>()) - std::max(cone.ra, cone.rb) <
         clearing_radius;
}

/// Appends tree cones (trunk first, then branches) drawn from `rng`.
void make_tree(const ForestSpec& spec, const Ground& ground, double x, double y, Rng& rng,
               std::vector<Cone>& out) {
  const double r0 = draw(rng, spec.trunk_radius);
  const double height = draw(rng, spec.trunk_height);
  const double taper = draw(rng, spec.taper);
  const double lean = rng.uniform(0.0, spec.max_lean);
  const double azimuth = rng.uniform(0.0, kTwoPi);
  const Eigen::Vector3d d(std::sin(lean) * std::cos(azimuth), std::sin(lean) * std::sin(azimuth), std::cos(lean));
  const Eigen::Vector3d base(x, y, ground.height(x, y));
  const double r_top = taper * r0;
  const double dr_dh = (r_top - r0) / height;  // radius change per metre of axis
  const auto trunk_radius_at = [&](double h) { return r0 + dr_dh * h; };
  out.push_back(Cone{base - spec.trunk_sink * d, base + height * d, trunk_radius_at(-spec.trunk_sink), r_top});

  const int branches = draw(rng, spec.branch_count);
  for (int n = 0; n < branches; ++n) {
    const double h = std::min(draw(rng, spec.branch_height), 0.9 * height);
    const double az = rng.uniform(0.0, kTwoPi);
    const double elevation = draw(rng, spec.branch_elevation);
    const double length = draw(rng, spec.branch_length);
    const double rt = trunk_radius_at(h);
    const double rb = std::min(draw(rng, spec.branch_radius), 0.9 * rt);
    const double btaper = draw(rng, spec.branch_taper);
    const Eigen::Vector3d e(std::cos(elevation) * std::cos(az), std::cos(elevation) * std::sin(az), std::sin(elevation));
    const Eigen::Vector3d root = base + h * d;
    out.push_back(Cone{root, root + (rt + length) * e, rb, rb * btaper});
  }
}

}  // namespace

Ground generate_ground(const ForestSpec& spec, std::uint64_t seed) {
  Ground g;
  g.z0 = 0.0;
  if (!spec.rough_ground) return g;
  g.rough = true;
  g.cell = spec.ground_cell;
  g.origin = Eigen::Vector2d(-spec.ground_margin, -0.5 * spec.width - spec.ground_margin);
  g.nx = static_cast<int>(std::ceil((spec.length + 2.0 * spec.ground_margin) / g.cell)) + 1;
  g.ny = static_cast<int>(std::ceil((spec.width + 2.0 * spec.ground_margin) / g.cell)) + 1;
  struct Wave { double kx, ky, phase; };
  Rng rng(derive_seed({seed, purpose(SeedPurpose::kGround)}));
  std::vector<Wave> waves(kGroundWaves);
  for (auto& w : waves) {
    const double k = kTwoPi / draw(rng, spec.ground_wavelength);
    const double dir = rng.uniform(0.0, kTwoPi);
    w = {k * std::cos(dir), k * std::sin(dir), rng.uniform(0.0, kTwoPi)};
  }
  // Each cosine has variance 1/2, so the sum scaled by sqrt(2 / n) has RMS 1.
  // cos(kx x + ky y + phase) = cos(kx x) cos(ky y + phase) - sin(kx x) sin(ky y + phase):
  // nx + ny sines and cosines per wave instead of nx * ny.
  const double scale = spec.ground_roughness * std::sqrt(2.0 / kGroundWaves);
  const auto nx = static_cast<std::size_t>(g.nx), ny = static_cast<std::size_t>(g.ny);
  g.heights.assign(nx * ny, 0.0);
  std::vector<double> cx(nx), sx(nx), cy(ny), sy(ny);
  for (const auto& w : waves) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double x = g.origin.x() + g.cell * static_cast<double>(i);
      cx[i] = std::cos(w.kx * x);
      sx[i] = std::sin(w.kx * x);
    }
    for (std::size_t j = 0; j < ny; ++j) {
      const double y = g.origin.y() + g.cell * static_cast<double>(j);
      cy[j] = std::cos(w.ky * y + w.phase);
      sy[j] = std::sin(w.ky * y + w.phase);
    }
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) g.heights[i + nx * j] += cx[i] * cy[j] - sx[i] * sy[j];
  }
  for (double& h : g.heights) h *= scale;
  return g;
}

Forest generate_forest(const ForestSpec& spec, std::uint64_t seed) {
  spec.validate();
  Forest f;
  f.mission.area_min = Eigen::Vector2d(0.0, -0.5 * spec.width);
  f.mission.area_max = Eigen::Vector2d(spec.length, 0.5 * spec.width);
  f.geometry.ground = generate_ground(spec, seed);
  f.mission.ground = f.geometry.ground;
  const Eigen::Vector2d start_xy(0.0, 0.0), goal_xy(spec.goal_distance, 0.0);
  f.mission.start = Eigen::Vector3d(start_xy.x(), start_xy.y(), f.geometry.ground.height(start_xy.x(), start_xy.y()) + spec.flight_height);
  f.mission.goal = Eigen::Vector3d(goal_xy.x(), goal_xy.y(), f.geometry.ground.height(goal_xy.x(), goal_xy.y()) + spec.flight_height);
  const double area = spec.length * spec.width;

  const auto tree_purpose = purpose(SeedPurpose::kTreePositions);
  const std::uint64_t n_trees = Rng(derive_seed({seed, tree_purpose})).poisson(spec.density * area);
  // Upper bound (every candidate kept, most branches): no regrowth while filling.
  f.geometry.cones.reserve(static_cast<std::size_t>(n_trees) * (1u + static_cast<std::size_t>(spec.branch_count.max)));
  f.trees.reserve(static_cast<std::size_t>(n_trees));
  std::vector<Cone> cones;
  for (std::uint64_t k = 0; k < n_trees; ++k) {
    Rng pos(derive_seed({seed, tree_purpose, k}));
    const double x = pos.uniform(f.mission.area_min.x(), f.mission.area_max.x());
    const double y = pos.uniform(f.mission.area_min.y(), f.mission.area_max.y());
    Rng shape(derive_seed({seed, purpose(SeedPurpose::kTreeShape), k}));
    cones.clear();
    make_tree(spec, f.geometry.ground, x, y, shape, cones);
    const bool rejected = std::any_of(cones.begin(), cones.end(), [&](const Cone& c) {
      return enters_clearing(c, start_xy, spec.clearing_radius) || enters_clearing(c, goal_xy, spec.clearing_radius);
    });
    if (rejected) continue;
    TreeInfo info;
    info.index = static_cast<std::uint32_t>(k);
    info.base_xy = Eigen::Vector2d(x, y);
    info.first_cone = static_cast<std::uint32_t>(f.geometry.cones.size());
    info.cone_count = static_cast<std::uint32_t>(cones.size());
    f.trees.push_back(info);
    f.geometry.cones.insert(f.geometry.cones.end(), cones.begin(), cones.end());
  }

  const auto bush_purpose = purpose(SeedPurpose::kBushes);
  const std::uint64_t n_bushes = Rng(derive_seed({seed, bush_purpose})).poisson(spec.bush_density * area);
  for (std::uint64_t k = 0; k < n_bushes; ++k) {
    Rng rng(derive_seed({seed, bush_purpose, k}));
    const double x = rng.uniform(f.mission.area_min.x(), f.mission.area_max.x());
    const double y = rng.uniform(f.mission.area_min.y(), f.mission.area_max.y());
    const double radius = draw(rng, spec.bush_radius);
    const Eigen::Vector2d xy(x, y);
    if ((xy - start_xy).norm() < spec.clearing_radius + radius || (xy - goal_xy).norm() < spec.clearing_radius + radius)
      continue;
    f.geometry.spheres.push_back(Sphere{Eigen::Vector3d(x, y, f.geometry.ground.height(x, y) + spec.bush_lift * radius), radius});
  }
  return f;
}

}  // namespace rappids
