// Ground truth distances: the shape distance functions against analytic
// cases and dense surface sampling, and GroundTruth::clearance (grid search)
// against brute force over all shapes in real forests, flat and rough.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "scenes/forest_generator.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/random.hpp"
#include "scenes/shape_distance.hpp"

namespace rappids {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586;

Eigen::Vector3d random_unit(Rng& rng) {
  const double z = rng.uniform(-1.0, 1.0), az = rng.uniform(0.0, kTwoPi), s = std::sqrt(1.0 - z * z);
  return {s * std::cos(az), s * std::sin(az), z};
}

Cone random_cone(Rng& rng) {
  Cone c;
  c.a = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  c.b = c.a + rng.uniform(0.2, 3.0) * random_unit(rng);
  c.ra = rng.uniform(0.02, 0.6);
  c.rb = rng.uniform(0.02, 0.6);
  return c;
}

struct Frame {
  Eigen::Vector3d u, e1, e2;
};
Frame frame_of(const Cone& c) {
  const Eigen::Vector3d u = (c.b - c.a).normalized();
  const Eigen::Vector3d e1 = u.cross(std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).normalized();
  return {u, e1, u.cross(e1)};
}

// Minimum of f over the rectangle [lo, hi] in 2-D: a coarse grid, then
// repeated local refinement around the best few coarse cells.
double minimise_2d(const std::function<double(double, double)>& f, std::array<double, 2> lo, std::array<double, 2> hi,
                   int coarse) {
  struct Cand { double v, x, y; };
  std::vector<Cand> cands;
  const double hx = (hi[0] - lo[0]) / coarse, hy = (hi[1] - lo[1]) / coarse;
  for (int i = 0; i <= coarse; ++i)
    for (int j = 0; j <= coarse; ++j) {
      const double x = lo[0] + i * hx, y = lo[1] + j * hy;
      cands.push_back({f(x, y), x, y});
    }
  std::partial_sort(cands.begin(), cands.begin() + 4, cands.end(), [](const Cand& a, const Cand& b) { return a.v < b.v; });
  double best = cands[0].v;
  for (int c = 0; c < 4; ++c) {
    Cand cur = cands[c];
    double sx = hx, sy = hy;
    for (int level = 0; level < 8; ++level) {
      Cand next = cur;
      for (int i = -5; i <= 5; ++i)
        for (int j = -5; j <= 5; ++j) {
          const double x = std::clamp(cur.x + 0.2 * i * sx, lo[0], hi[0]), y = std::clamp(cur.y + 0.2 * j * sy, lo[1], hi[1]);
          const double v = f(x, y);
          if (v < next.v) next = {v, x, y};
        }
      cur = next;
      sx *= 0.3;
      sy *= 0.3;
    }
    best = std::min(best, cur.v);
  }
  return best;
}

// Distance from p to the cone's surface by sampling the lateral surface and
// both caps on a parameter grid with refinement.
double sampled_cone_surface_distance(const Cone& c, const Eigen::Vector3d& p) {
  const Frame fr = frame_of(c);
  const auto radial = [&](double th) { return std::cos(th) * fr.e1 + std::sin(th) * fr.e2; };
  const double lateral = minimise_2d(
      [&](double th, double t) { return (c.a + t * (c.b - c.a) + (c.ra + t * (c.rb - c.ra)) * radial(th) - p).norm(); },
      {-kTwoPi, 0.0}, {2 * kTwoPi, 1.0}, 90);  // theta range wider than 2 pi: no seam at the boundary
  const double cap_a = minimise_2d([&](double th, double f) { return (c.a + f * c.ra * radial(th) - p).norm(); },
                                   {-kTwoPi, 0.0}, {2 * kTwoPi, 1.0}, 60);
  const double cap_b = minimise_2d([&](double th, double f) { return (c.b + f * c.rb * radial(th) - p).norm(); },
                                   {-kTwoPi, 0.0}, {2 * kTwoPi, 1.0}, 60);
  return std::min(lateral, std::min(cap_a, cap_b));
}

bool inside_cone(const Cone& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d u = (c.b - c.a).normalized();
  const double L = (c.b - c.a).norm(), s = (p - c.a).dot(u);
  const double r = ((p - c.a) - s * u).norm();
  return s >= 0 && s <= L && r <= c.ra + (c.rb - c.ra) * s / L;
}

// Moving off a convex solid along an outward normal (any normal of the
// normal cone at an edge) by t puts the point exactly at distance t.
TEST(ShapeDistance, ConeAlongOutwardNormals) {
  Rng rng(1);
  for (int n = 0; n < 2000; ++n) {
    const Cone c = random_cone(rng);
    const Frame fr = frame_of(c);
    const double L = (c.b - c.a).norm();
    const double th = rng.uniform(0, kTwoPi);
    const Eigen::Vector3d radial = std::cos(th) * fr.e1 + std::sin(th) * fr.e2;
    const Eigen::Vector3d side_normal = (-(c.rb - c.ra) * fr.u + L * radial).normalized();
    const double t = rng.uniform(1e-3, 2.0);
    // Lateral surface.
    const double f = rng.uniform(0.02, 0.98);
    const Eigen::Vector3d q = c.a + f * (c.b - c.a) + (c.ra + f * (c.rb - c.ra)) * radial;
    EXPECT_NEAR(cone_distance(c, q + t * side_normal), t, 1e-9);
    EXPECT_NEAR(cone_distance(c, q), 0.0, 1e-9);
    // Cap interiors.
    const double rho = rng.uniform(0.0, 0.98);
    EXPECT_NEAR(cone_distance(c, c.a + rho * c.ra * radial - t * fr.u), t, 1e-9);
    EXPECT_NEAR(cone_distance(c, c.b + rho * c.rb * radial + t * fr.u), t, 1e-9);
    // Rims: a mix of the cap normal and the side normal.
    const double w = rng.uniform(0.0, 1.0);
    EXPECT_NEAR(cone_distance(c, c.a + c.ra * radial + t * (w * -fr.u + (1 - w) * side_normal).normalized()), t, 1e-9);
    EXPECT_NEAR(cone_distance(c, c.b + c.rb * radial + t * (w * fr.u + (1 - w) * side_normal).normalized()), t, 1e-9);
    // Inside.
    const double fi = rng.uniform(0.0, 1.0);
    const Eigen::Vector3d inner = c.a + fi * (c.b - c.a) + rng.uniform(0.0, 0.999) * (c.ra + fi * (c.rb - c.ra)) * radial;
    EXPECT_EQ(cone_distance(c, inner), 0.0);
  }
}

// The cone distance against the distance to points densely sampled on the
// cone's surface (refined), for random points around it.
TEST(ShapeDistance, ConeAgainstSurfaceSampling) {
  Rng rng(2);
  int outside = 0;
  for (int n = 0; n < 150; ++n) {
    const Cone c = random_cone(rng);
    const Eigen::Vector3d p = 0.5 * (c.a + c.b) + rng.uniform(0.0, 2.5) * random_unit(rng);
    const double d = cone_distance(c, p);
    if (inside_cone(c, p)) {
      EXPECT_EQ(d, 0.0);
      continue;
    }
    ++outside;
    const double sampled = sampled_cone_surface_distance(c, p);
    EXPECT_LE(d, sampled + 1e-9) << n;       // the surface samples are on the solid
    EXPECT_LE(sampled - d, 1e-4) << n;       // and the sampling finds the nearest point
  }
  EXPECT_GT(outside, 100);
}

TEST(ShapeDistance, SphereAndTriangle) {
  const Sphere s{{1, 2, 3}, 0.5};
  EXPECT_NEAR(sphere_distance(s, {1, 2, 5}), 1.5, 1e-12);
  EXPECT_EQ(sphere_distance(s, {1.1, 2, 3}), 0.0);
  Rng rng(3);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d a(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Eigen::Vector3d b = a + 0.6 * random_unit(rng), c = a + 0.6 * random_unit(rng);
    const Eigen::Vector3d p(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
    const double d = point_triangle_distance(p, a, b, c);
    // Sampled over barycentric coordinates (u, v) with u + v <= 1 (folded).
    const double sampled = minimise_2d(
        [&](double u, double v) {
          if (u + v > 1.0) { const double t = u; u = 1.0 - v; v = 1.0 - t; }
          return (a + u * (b - a) + v * (c - a) - p).norm();
        },
        {0.0, 0.0}, {1.0, 1.0}, 60);
    EXPECT_LE(d, sampled + 1e-9);
    EXPECT_LE(sampled - d, 1e-5);
  }
}

// Brute force: min over every shape and every ground triangle.
double brute_ground(const Ground& g, const Eigen::Vector3d& p) {
  if (!g.rough) return std::max(p.z() - g.z0, 0.0);
  if (p.z() <= g.height(p.x(), p.y())) return 0.0;
  double best = kInf;
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) {
      const auto v = [&](int di, int dj) {
        return Eigen::Vector3d(g.origin.x() + g.cell * (i + di), g.origin.y() + g.cell * (j + dj), g.vertex_height(i + di, j + dj));
      };
      best = std::min({best, point_triangle_distance(p, v(0, 0), v(1, 0), v(1, 1)), point_triangle_distance(p, v(0, 0), v(1, 1), v(0, 1))});
    }
  return best;
}

NearestSurface brute_trees(const Forest& f, const Eigen::Vector3d& p) {
  NearestSurface best{kInf, SurfaceKind::kNone, 0};
  for (std::size_t k = 0; k < f.geometry.cones.size(); ++k) {
    const double d = cone_distance(f.geometry.cones[k], p);
    if (d < best.distance) best = {d, SurfaceKind::kCone, static_cast<std::uint32_t>(k)};
  }
  for (std::size_t k = 0; k < f.geometry.spheres.size(); ++k) {
    const double d = sphere_distance(f.geometry.spheres[k], p);
    if (d < best.distance) best = {d, SurfaceKind::kSphere, static_cast<std::uint32_t>(k)};
  }
  return best;
}

void check_against_brute_force(const ForestSpec& spec, std::uint64_t seed, int n_points, double grid_cell) {
  const Forest forest = generate_forest(spec, seed);
  const GroundTruth gt(forest.geometry, grid_cell);
  Rng rng(seed * 7 + 1);
  int zero = 0, ground_nearest = 0, tree_nearest = 0;
  for (int n = 0; n < n_points; ++n) {
    // Mostly flight-like points in the area, some far outside it.
    Eigen::Vector3d p;
    if (n % 10 == 9) {
      p = Eigen::Vector3d(rng.uniform(-30, 70), rng.uniform(-40, 40), rng.uniform(-1.0, 25.0));
    } else {
      p = Eigen::Vector3d(rng.uniform(-1, spec.length + 1), rng.uniform(-0.5 * spec.width - 1, 0.5 * spec.width + 1),
                          rng.uniform(-0.3, 4.0));
    }
    const double g = brute_ground(forest.geometry.ground, p);
    const NearestSurface t = brute_trees(forest, p);
    const double expected = std::min(g, t.distance);
    const NearestSurface got = gt.nearest(p);
    ASSERT_NEAR(gt.clearance(p), expected, 1e-12) << p.transpose();
    ASSERT_EQ(got.distance, gt.clearance(p));
    ASSERT_NEAR(gt.distance_to_ground(p), g, 1e-12) << p.transpose();
    ASSERT_NEAR(gt.clearance_to_trees(p), t.distance, 1e-12) << p.transpose();
    if (expected == 0.0) {
      ++zero;
    } else if (t.distance < g - 1e-9) {
      ++tree_nearest;
      EXPECT_EQ(got.kind, t.kind);
      EXPECT_EQ(got.index, t.index);
    } else if (g < t.distance - 1e-9) {
      ++ground_nearest;
      EXPECT_EQ(got.kind, SurfaceKind::kGround);
    }
  }
  // The point set exercises all cases.
  EXPECT_GT(zero, 0);
  EXPECT_GT(ground_nearest, n_points / 10);
  EXPECT_GT(tree_nearest, n_points / 10);
}

TEST(GroundTruth, ClearanceEqualsBruteForceFlat) {
  ForestSpec spec;
  spec.density = 0.2;
  spec.bush_density = 0.05;
  check_against_brute_force(spec, 5, 4000, 1.0);
  check_against_brute_force(spec, 6, 1000, 0.37);  // another grid size, same answers
}

TEST(GroundTruth, ClearanceEqualsBruteForceRough) {
  ForestSpec spec;
  spec.density = 0.2;
  spec.bush_density = 0.05;
  spec.rough_ground = true;
  spec.ground_roughness = 0.3;
  spec.ground_wavelength = {1.5, 4.0};
  check_against_brute_force(spec, 8, 2000, 1.0);
}

TEST(GroundTruth, AnalyticScene) {
  Forest f;
  f.mission.area_max = Eigen::Vector2d(10, 10);
  f.geometry.cones.push_back(Cone{{5, 5, -0.5}, {5, 5, 10}, 0.5, 0.5});
  f.geometry.spheres.push_back(Sphere{{2, 2, 1}, 0.5});
  f.geometry.ground.z0 = -0.2;
  const GroundTruth gt(f.geometry);
  EXPECT_NEAR(gt.clearance({7, 5, 3}), 1.5, 1e-12);   // to the cylinder
  EXPECT_NEAR(gt.clearance({2, 2, 2}), 0.5, 1e-12);   // to the sphere
  EXPECT_NEAR(gt.clearance({9, 9, 0.3}), 0.5, 1e-12); // to the ground
  EXPECT_EQ(gt.clearance({5.2, 5, 3}), 0.0);          // inside the trunk
  EXPECT_EQ(gt.clearance({9, 9, -1}), 0.0);           // below ground
  EXPECT_NEAR(gt.clearance_to_trees({5, 5, 12}), 2.0, 1e-12);  // above the top cap
  EXPECT_NEAR(gt.clearance_to_trees({105, 5, 3}), 99.5, 1e-9);  // far outside the grid
  EXPECT_EQ(gt.nearest({9, 9, 0.3}).kind, SurfaceKind::kGround);
  EXPECT_EQ(gt.nearest({2, 2, 2}).kind, SurfaceKind::kSphere);
  EXPECT_EQ(gt.nearest({7, 5, 3}).kind, SurfaceKind::kCone);
  // An empty forest: only the ground.
  Forest empty;
  const GroundTruth g0(empty.geometry);
  EXPECT_EQ(g0.clearance_to_trees({1, 2, 3}), kInf);
  EXPECT_NEAR(g0.clearance({1, 2, 3}), 3.0, 1e-12);
}

TEST(GroundTruth, RejectsBadInput) {
  Forest f;
  f.geometry.cones.push_back(Cone{{0, 0, 0}, {0, 0, 0}, 0.1, 0.1});
  EXPECT_THROW(GroundTruth{f.geometry}, std::invalid_argument);
  f.geometry.cones[0] = Cone{{0, 0, 0}, {0, 0, 1}, 0.0, 0.1};
  EXPECT_THROW(GroundTruth{f.geometry}, std::invalid_argument);
  f.geometry.cones.clear();
  f.geometry.spheres.push_back(Sphere{{0, 0, 0}, -1.0});
  EXPECT_THROW(GroundTruth{f.geometry}, std::invalid_argument);
  const GroundTruth ok(SceneGeometry{});
  EXPECT_THROW(ok.clearance({std::nan(""), 0, 0}), std::invalid_argument);
  EXPECT_THROW(GroundTruth(SceneGeometry{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rappids
