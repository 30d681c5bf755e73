// The top-down map of mesh scenes: pixels are mesh-coloured exactly where a
// triangle reaches the pixel's square at flight heights or the pixel's
// centre there is inside a solid (kMesh), or a triangle reaches it only
// above or below them (kMeshOther): against a brute-force 3-D triangle/box
// separating-axis test over every triangle and every pixel, and
// GroundTruth's inside test (clearance 0) for the solids.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "scenes/ground_truth.hpp"
#include "scenes/mesh_scene.hpp"
#include "scenes/random.hpp"
#include "scenes/top_down_map.hpp"

namespace rappids {
namespace {

/// Does triangle (a, b, c) meet the closed box [lo, hi]? The 13-axis
/// separating-axis test (box normals, triangle normal, edge x box axis),
/// written independently of the map's clip-and-project test.
bool triangle_meets_box_3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                           const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const std::array<Eigen::Vector3d, 3> v = {a - centre, b - centre, c - centre};
  std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                       (v[1] - v[0]).cross(v[2] - v[0])};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) axes.push_back((v[(i + 1) % 3] - v[i]).cross(Eigen::Vector3d::Unit(k)));
  for (const Eigen::Vector3d& L : axes) {
    if (L.squaredNorm() == 0.0) continue;
    const double p0 = v[0].dot(L), p1 = v[1].dot(L), p2 = v[2].dot(L);
    const double r = half.x() * std::abs(L.x()) + half.y() * std::abs(L.y()) + half.z() * std::abs(L.z());
    if (std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r) return false;
  }
  return true;
}

constexpr double kAllZ = 1e9;  // "any height" for the brute force [m]

/// Every pixel of `map` against every triangle of `mesh`: kMesh iff some
/// triangle meets the pixel's square x the band, kMeshOther iff some meets
/// it at any height but none in the band, neither otherwise. Pixels under
/// the start and goal markers (drawn last) are skipped. Returns the number
/// of kMesh and kMeshOther pixels seen.
std::pair<int, int> expect_mesh_pixels_match_brute_force(const TopDownMap& map, const TriangleMesh& mesh) {
  SceneGeometry g;
  g.mesh = mesh;
  const GroundTruth truth(g);  // its own inside test (pseudo-normals), at float vertices
  const double z_mid = 0.5 * (map.band_z_lo + map.band_z_hi);
  int dark = 0, light = 0, mismatches = 0;
  for (int row = 0; row < map.image.height; ++row) {
    for (int col = 0; col < map.image.width; ++col) {
      const Rgb got = map.image.at(col, row);
      if (got == MapColours::kStart || got == MapColours::kGoal) continue;
      const auto [lo, hi] = map.pixel_cell(col, row);
      bool in_band = false, anywhere = false;
      for (const auto& t : mesh.triangles) {
        const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        in_band = in_band || triangle_meets_box_3d(a, b, c, {lo.x(), lo.y(), map.band_z_lo}, {hi.x(), hi.y(), map.band_z_hi});
        anywhere = anywhere || triangle_meets_box_3d(a, b, c, {lo.x(), lo.y(), -kAllZ}, {hi.x(), hi.y(), kAllZ});
        if (in_band) break;
      }
      const Eigen::Vector2d centre = map.pixel_centre(col, row);
      in_band = in_band || truth.clearance_to_trees({centre.x(), centre.y(), z_mid}) == 0.0;
      const bool ok = in_band ? got == MapColours::kMesh
                              : (anywhere ? got == MapColours::kMeshOther
                                          : got != MapColours::kMesh && got != MapColours::kMeshOther);
      if (!ok && ++mismatches <= 5)
        ADD_FAILURE() << "pixel (" << col << ", " << row << "), cell x [" << lo.x() << ", " << hi.x() << "] y ["
                      << lo.y() << ", " << hi.y() << "]: brute force says "
                      << (in_band ? "in band" : anywhere ? "outside the band" : "no triangle");
      dark += got == MapColours::kMesh;
      light += got == MapColours::kMeshOther;
    }
  }
  EXPECT_EQ(mismatches, 0);
  return {dark, light};
}

/// Appends the closed box [lo, hi] as 12 outward triangles.
void append_box(TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()});
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({base + q[0], base + q[1], base + q[2]});
    m.triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

Forest scene_with(const TriangleMesh& mesh) {
  Forest f;
  f.geometry.mesh = mesh;
  f.mission.area_min = Eigen::Vector2d(-2, -6);
  f.mission.area_max = Eigen::Vector2d(22, 6);
  f.mission.start = Eigen::Vector3d(0, 0, 1.5);
  f.mission.goal = Eigen::Vector3d(20, 0, 1.5);
  return f;
}

TEST(TopDownMapMesh, TriangleSlabTestEqualsTheBruteForceOnRandomTriangles) {
  Rng rng(derive_seed({7, 1}));
  int met = 0;
  for (int k = 0; k < 20000; ++k) {
    std::array<Eigen::Vector3d, 3> p;
    for (auto& v : p) v = {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 3)};
    if (k % 4 == 0) p[2].head<2>() = p[0].head<2>() + rng.uniform(-1, 2) * (p[1] - p[0]).head<2>();  // vertical
    const Eigen::Vector2d lo(rng.uniform(-1.5, 1), rng.uniform(-1.5, 1));
    const Eigen::Vector2d hi = lo + Eigen::Vector2d(rng.uniform(0, 0.8), rng.uniform(0, 0.8));
    const double z_lo = rng.uniform(-0.5, 2), z_hi = z_lo + rng.uniform(0, 1.5);
    const bool expected = triangle_meets_box_3d(p[0], p[1], p[2], {lo.x(), lo.y(), z_lo}, {hi.x(), hi.y(), z_hi});
    ASSERT_EQ(triangle_slab_meets_box(p[0], p[1], p[2], z_lo, z_hi, lo, hi), expected) << "case " << k;
    met += expected;
  }
  // Both answers are common (the test is not one-sided).
  EXPECT_GT(met, 2000);
  EXPECT_LT(met, 18000);
}

TEST(TopDownMapMesh, ABoxCoversExactlyTheCellsItsFootprintMeets) {
  TriangleMesh mesh;
  const Eigen::Vector3d lo(5.03, -1.27, 0.0), hi(7.41, 2.19, 2.0);
  append_box(mesh, lo, hi);
  TopDownMapOptions opt;
  opt.pixels_per_metre = 10;
  const Forest f = scene_with(mesh);
  const TopDownMap map = top_down_map(f, opt);
  int inside = 0;
  for (int row = 0; row < map.image.height; ++row)
    for (int col = 0; col < map.image.width; ++col) {
      const auto [clo, chi] = map.pixel_cell(col, row);
      const bool meets = clo.x() <= hi.x() && chi.x() >= lo.x() && clo.y() <= hi.y() && chi.y() >= lo.y();
      inside += meets;
      ASSERT_EQ(map.image.at(col, row) == MapColours::kMesh, meets) << col << ", " << row;
    }
  // Cells of 0.1 m from x = -4, y = 8: x 5.0 .. 7.5 and y -1.3 .. 2.2.
  EXPECT_EQ(inside, 25 * 35);
  EXPECT_EQ(expect_mesh_pixels_match_brute_force(map, mesh).second, 0);
}

TEST(TopDownMapMesh, WallsLintelsAndTerrainAgainstTheBruteForce) {
  TriangleMesh mesh;
  append_box(mesh, {3.02, -3.13, 0.0}, {3.37, 3.11, 4.0});    // a wall across the route
  append_box(mesh, {9.96, -2.51, 2.61}, {10.33, 2.47, 3.2});  // a lintel above the band (1.5 +- 1 m)
  append_box(mesh, {14.1, 0.53, -0.4}, {15.2, 1.94, 0.31});   // a crate below it
  // A one-sided vertical quad (an open surface) and a slanted roof through the band.
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), {{17.03, -4.1, 0}, {18.71, -2.2, 0}, {18.71, -2.2, 3}, {17.03, -4.1, 3},
                                             {5.5, 2.9, 0.2}, {8.3, 4.6, 3.4}, {6.1, 5.3, 0.9}});
  mesh.triangles.insert(mesh.triangles.end(), {{base, base + 1, base + 2}, {base, base + 2, base + 3},
                                               {base + 4, base + 5, base + 6}});
  TopDownMapOptions opt;
  opt.pixels_per_metre = 7.3;  // cell borders off the vertices' decimals (no ties)
  const TopDownMap map = top_down_map(scene_with(mesh), opt);
  EXPECT_DOUBLE_EQ(map.band_z_lo, 0.5);
  EXPECT_DOUBLE_EQ(map.band_z_hi, 2.5);
  const auto [dark, light] = expect_mesh_pixels_match_brute_force(map, mesh);
  EXPECT_GT(dark, 100);
  EXPECT_GT(light, 100);  // the lintel and the crate
  // The 4 m wall is dark across its whole footprint (its inside is solid through the band).
  const Eigen::Vector2d px = map.to_pixel({3.2, 0.0});
  EXPECT_EQ(map.image.at(static_cast<int>(px.x()), static_cast<int>(px.y())), MapColours::kMesh);
}

TEST(TopDownMapMesh, TheShippedYardAgainstTheBruteForce) {
  MeshSceneSpec spec;
  spec.path = std::string(RAPPIDS_TEST_SOURCE_DIR) + "/bench/suites/meshes/yard.obj";
  spec.import.unit_m = 0.01;
  spec.import.up = UpAxis::kY;
  spec.missions = {MeshMission{{0, 0, 1.5}, {30, 0, 1.5}}};
  const Forest f = load_mesh_scene(spec, 0);
  ASSERT_EQ(f.geometry.mesh.triangles.size(), 15u * 12u);
  TopDownMapOptions opt;
  opt.pixels_per_metre = 7.3;
  opt.show_clearings = false;
  const TopDownMap map = top_down_map(f, opt);
  const auto [dark, light] = expect_mesh_pixels_match_brute_force(map, f.geometry.mesh);
  EXPECT_GT(dark, 200);
  EXPECT_GT(light, 0);  // the arch's lintel (z 2.6 .. 3.2) is above the band where no post is under it
  // A 4 m pillar (7.0 .. 7.4, -0.8 .. -0.4) is solid at flight height all through, not only at its walls.
  const Eigen::Vector2d px = map.to_pixel({7.2, -0.6});
  EXPECT_EQ(map.image.at(static_cast<int>(px.x()), static_cast<int>(px.y())), MapColours::kMesh);
  const Eigen::Vector2d lintel = map.to_pixel({20.2, 0.0});
  EXPECT_EQ(map.image.at(static_cast<int>(lintel.x()), static_cast<int>(lintel.y())), MapColours::kMeshOther);
}

TEST(TopDownMapMesh, BadBandMarginIsRefused) {
  TopDownMapOptions opt;
  opt.band_margin = -1;
  EXPECT_THROW(top_down_map(scene_with({}), opt), std::invalid_argument);
}

}  // namespace
}  // namespace rappids
