// Mesh scenes: clearance on triangles against brute force over all
// triangles (and an independent inside test by ray parity), the mesh
// checks' errors, the Assimp import (units, up axis, formats, bad files),
// and an analytic forest exported to OBJ and re-imported: the same depth
// images within the tessellation error, and the same collisions of swept
// spheres along scripted paths.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "scenes/depth_camera.hpp"
#include "scenes/embree_device.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/mesh_check.hpp"
#include "scenes/mesh_distance.hpp"
#include "scenes/mesh_import.hpp"
#include "scenes/mesh_scene.hpp"
#include "scenes/obj_export.hpp"
#include "scenes/random.hpp"
#include "scenes/shape_distance.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.141592653589793;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rappids_mesh_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

/// Crossings of the ray p + s d (s > 0) with the triangles of `component`
/// (Moller-Trumbore); odd means inside a closed component.
int crossings(const TriangleMesh& m, const MeshTopology& topo, std::uint32_t component, const Eigen::Vector3d& p,
              const Eigen::Vector3d& d) {
  int n = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (topo.component[t] != component) continue;
    const Eigen::Vector3d a = m.vertices[m.triangles[t][0]], b = m.vertices[m.triangles[t][1]],
                          c = m.vertices[m.triangles[t][2]];
    const Eigen::Vector3d e1 = b - a, e2 = c - a, h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det > 0) ++n;
  }
  return n;
}

/// A small scene mesh: a few frustums and spheres (closed, overlapping
/// like branches in trunks) and an open terrain sheet.
TriangleMesh sample_mesh() {
  TriangleMesh m;
  append_cone_mesh(Cone{{0, 0, 0}, {0, 0, 6}, 0.3, 0.15}, 12, m);
  append_cone_mesh(Cone{{0, 0, 2}, {1.5, 0.3, 3.5}, 0.08, 0.04}, 7, m);  // starts inside the trunk
  append_cone_mesh(Cone{{3, -1, 0}, {3.4, -1.2, 5}, 0.25, 0.1}, 9, m);
  append_sphere_mesh(Sphere{{-2, 2, 0.5}, 0.7}, 10, 6, m);
  // An open, bumpy sheet (a surface, no inside).
  const int n = 8;
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.vertices.push_back({-4.0 + i, -4.0 + j, -0.3 + 0.2 * std::sin(1.3 * i) * std::cos(0.7 * j)});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto v = [&](int a, int b) { return base + static_cast<std::uint32_t>(a + n * b); };
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

TEST(MeshDistance, EqualsBruteForceOverAllTriangles) {
  const TriangleMesh m = sample_mesh();
  const MeshDistance md(m, "sample");
  const MeshTopology& topo = md.topology();
  int closed = 0, open = 0;
  for (int o : topo.component_orientation) (o != 0 ? closed : open)++;
  EXPECT_EQ(closed, 4);  // three frustums and the sphere
  EXPECT_EQ(open, 1);    // the sheet
  Rng rng(11);
  int inside = 0, outside = 0;
  for (int k = 0; k < 4000; ++k) {
    // Half the points near the surfaces (where the pruning and the sign matter).
    Eigen::Vector3d p(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 7));
    if (k % 2 == 0) {
      const auto& v = m.vertices[static_cast<std::size_t>(rng.uniform(0, 0.999999) * m.vertices.size())];
      p = v + 0.3 * Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    }
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& t : m.triangles)
      brute = std::min(brute, point_triangle_distance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
    bool in = false;
    const Eigen::Vector3d dir = Eigen::Vector3d(0.3172, -0.5121, 0.7983).normalized();
    for (std::uint32_t c = 0; c < topo.component_orientation.size(); ++c)
      if (topo.component_orientation[c] != 0 && crossings(m, topo, c, p, dir) % 2 == 1) in = true;
    const MeshDistance::Nearest got = md.nearest(p);
    ASSERT_NE(got.triangle, MeshDistance::kNoTriangle);
    if (in) {
      ++inside;
      EXPECT_EQ(got.distance, 0.0) << "inside at " << p.transpose();
    } else {
      ++outside;
      EXPECT_NEAR(got.distance, brute, 1e-12 * (1 + brute)) << p.transpose();
      const auto& t = m.triangles[got.triangle];
      EXPECT_NEAR(point_triangle_distance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]), brute, 1e-12);
      // A bound below the distance finds nothing; above it finds the same.
      EXPECT_EQ(md.nearest(p, 0.999 * brute).triangle, MeshDistance::kNoTriangle);
      EXPECT_NEAR(md.nearest(p, 1.001 * brute + 1e-9).distance, brute, 1e-12 * (1 + brute));
    }
  }
  EXPECT_GT(inside, 200);  // both cases are exercised
  EXPECT_GT(outside, 2000);
}

TEST(MeshDistance, GroundTruthReportsTheMeshAndItsTriangle) {
  SceneGeometry g;
  g.ground.z0 = -10;
  append_cone_mesh(Cone{{0, 0, 0}, {0, 0, 4}, 0.5, 0.5}, 16, g.mesh);
  const GroundTruth gt(g);
  const NearestSurface s = gt.nearest({2.0, 0.0, 2.0});
  EXPECT_EQ(s.kind, SurfaceKind::kMesh);
  const double R = 0.5 / std::cos(kPi / 16);  // the circumscribed 16-gon's vertex on +x
  EXPECT_NEAR(s.distance, 2.0 - R, 1e-6);
  EXPECT_EQ(gt.clearance({0.1, 0.1, 2.0}), 0.0);  // inside the solid
  EXPECT_NEAR(gt.clearance_to_trees({0, 0, 6}), 2.0, 1e-6);
  // The swept sphere stops at the surface, from outside.
  const auto s_hit = gt.first_contact_segment({3, 0, 2}, {-3, 0, 2}, 0.5);
  ASSERT_TRUE(s_hit.has_value());
  EXPECT_NEAR(6.0 * *s_hit, 3.0 - 0.5 - R, 2e-3);
}

TEST(MeshCheck, BadMeshesGiveClearErrors) {
  TriangleMesh tet;
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const MeshTopology topo = check_mesh(tet, "tet");
  ASSERT_EQ(topo.component_orientation.size(), 1u);
  EXPECT_EQ(topo.component_orientation[0], 1);  // closed, outward
  EXPECT_EQ(topo.boundary_edges, 0u);

  EXPECT_EQ(error_of([] { check_mesh(TriangleMesh{}, "m"); }), "m has no triangles");
  TriangleMesh m = tet;
  m.vertices[2].y() = std::nan("");
  EXPECT_NE(error_of([&] { check_mesh(m, "m"); }).find("m.vertices[2] is not finite"), std::string::npos);
  m = tet;
  m.vertices[1].x() = 2e6;
  EXPECT_NE(error_of([&] { check_mesh(m, "m"); }).find("coordinate limit"), std::string::npos);
  m = tet;
  m.triangles[3][1] = 9;
  EXPECT_NE(error_of([&] { check_mesh(m, "m"); }).find("m.triangles[3] indexes vertex 9, but the mesh has 4 vertices"),
            std::string::npos);
  m = tet;
  m.triangles.push_back({0, 1, 1});
  EXPECT_NE(error_of([&] { check_mesh(m, "m"); }).find("m.triangles[4] is degenerate"), std::string::npos);
  m = tet;
  m.vertices.push_back({2, 0, 0});  // collinear with 0 and 1
  m.triangles.push_back({0, 1, 4});
  EXPECT_NE(error_of([&] { check_mesh(m, "m"); }).find("is degenerate (zero area)"), std::string::npos);
  // Non-manifold: a fin on the edge 0-1 (three triangles share it).
  m = tet;
  m.vertices.push_back({0.5, -1, -1});
  m.triangles.push_back({0, 1, 4});
  const std::string fin = error_of([&] { check_mesh(m, "m"); });
  EXPECT_NE(fin.find("m is not manifold: the edge (0, 0, 0) - (1, 0, 0) is shared by more than two triangles"),
            std::string::npos)
      << fin;
  // Duplicated vertices weld: the same fin through copies of 0 and 1 is still caught.
  m = tet;
  m.vertices.push_back({0, 0, 0});
  m.vertices.push_back({1, 0, 0});
  m.vertices.push_back({0.5, -1, -1});
  m.triangles.push_back({4, 5, 6});
  EXPECT_NE(error_of([&] { check_mesh(m, "m"); }).find("not manifold"), std::string::npos);
  // Huge: refused by its count before anything is built.
  TriangleMesh huge;
  huge.vertices = tet.vertices;
  huge.triangles.assign(MeshLimits::kMaxTriangles + 1, {0, 1, 2});
  EXPECT_NE(error_of([&] { check_mesh(huge, "m"); }).find("m has 5000001 triangles, more than the limit 5000000"),
            std::string::npos);
  // Inside out: closed, orientation -1; an open sheet: 0.
  m = tet;
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_EQ(check_mesh(m, "m").component_orientation[0], -1);
  m = tet;
  m.triangles.pop_back();
  EXPECT_EQ(check_mesh(m, "m").component_orientation[0], 0);
  EXPECT_EQ(check_mesh(m, "m").boundary_edges, 3u);
  // The scene refuses them too, naming the mesh.
  const EmbreeDevice device;
  SceneGeometry g;
  g.mesh = m;
  g.mesh.triangles.push_back({0, 1, 1});
  EXPECT_NE(error_of([&] { EmbreeScene(g, device); }).find("SceneGeometry.mesh.triangles[3] is degenerate"),
            std::string::npos);
  EXPECT_NE(error_of([&] { GroundTruth{g}; }).find("SceneGeometry.mesh.triangles[3] is degenerate"),
            std::string::npos);
}

TEST(MeshImport, UnitsUpAxisAndFormats) {
  const fs::path dir = temp_dir("import");
  // A tetrahedron in centimetres with y up.
  write_text(dir / "tet.obj", "v 0 0 0\nv 100 0 0\nv 0 0 -100\nv 0 100 0\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
  MeshImportOptions cm_y;
  cm_y.unit_m = 0.01;
  cm_y.up = UpAxis::kY;
  const TriangleMesh m = import_mesh((dir / "tet.obj").string(), cm_y);
  ASSERT_EQ(m.triangles.size(), 4u);
  // File (0, 100, 0) (up) is W (0, 0, 1); file (0, 0, -100) is W (0, 1, 0).
  bool up = false, side = false;
  for (const auto& v : m.vertices) {
    up = up || (v - Eigen::Vector3d(0, 0, 1)).norm() < 1e-12;
    side = side || (v - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12;
  }
  EXPECT_TRUE(up && side);
  // The rotation keeps the winding: the solid is closed and outward.
  const MeshTopology topo = check_mesh(m, "tet");
  EXPECT_EQ(topo.component_orientation[0], 1);
  // Quads are triangulated, points and lines dropped.
  write_text(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\nf 1 2 3 4\nl 1 5\np 5\n");
  EXPECT_EQ(import_mesh((dir / "quad.obj").string()).triangles.size(), 2u);
  // Other formats, from Debian's assimp-testmodels.
  const fs::path models = "/usr/share/assimp/models";
  for (const char* file : {"PLY/cube.ply", "PLY/cube_binary.ply", "STL/Spider_binary.stl",
                           "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", "OFF/Cube.off"}) {
    if (!fs::exists(models / file)) {
      ADD_FAILURE() << "assimp-testmodels is not installed (scripts/install-deps): " << (models / file);
      continue;
    }
    const TriangleMesh t = import_mesh((models / file).string());
    EXPECT_GE(t.triangles.size(), 12u) << file;
    EXPECT_NO_THROW(check_mesh(t, file)) << file;
  }
  fs::remove_all(dir);
}

TEST(MeshImport, BadFilesGiveClearErrors) {
  const fs::path dir = temp_dir("bad");
  const std::string missing = (dir / "missing.obj").string();
  EXPECT_EQ(error_of([&] { import_mesh(missing); }), "mesh file '" + missing + "' does not exist");
  EXPECT_NE(error_of([&] { import_mesh(dir.string()); }).find("is not a regular file"), std::string::npos);
  write_text(dir / "notes.txt2", "hello\n");
  EXPECT_NE(error_of([&] { import_mesh((dir / "notes.txt2").string()); }).find("not supported by Assimp"),
            std::string::npos);
  write_text(dir / "garbage.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1 2\n");
  EXPECT_NE(error_of([&] { import_mesh((dir / "garbage.ply").string()); }).find("could not be read"),
            std::string::npos);
  write_text(dir / "empty.obj", "# nothing\n");
  const std::string empty = error_of([&] { import_mesh((dir / "empty.obj").string()); });
  EXPECT_TRUE(empty.find("has no triangles") != std::string::npos || empty.find("could not be read") != std::string::npos)
      << empty;
  write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n");
  const std::string points = error_of([&] { import_mesh((dir / "points.obj").string()); });
  EXPECT_TRUE(points.find("has no triangles") != std::string::npos ||
              points.find("could not be read") != std::string::npos)
      << points;
  // Huge: refused by its size before it is read (a sparse file).
  const fs::path big = dir / "big.obj";
  { std::ofstream(big) << "v 0 0 0\n"; }
  fs::resize_file(big, kMaxMeshFileBytes + 1);
  EXPECT_NE(error_of([&] { import_mesh(big.string()); }).find("more than the limit 1073741824"), std::string::npos);
  fs::remove(big);
  EXPECT_NE(error_of([&] { import_mesh((dir / "points.obj").string(), MeshImportOptions{0.0}); })
                .find("MeshImportOptions.unit_m must be in"),
            std::string::npos);
  // A non-manifold file: refused when the scene is loaded, naming the file.
  write_text(dir / "fin.obj", "v 0 0 1\nv 1 0 1\nv 0 1 1\nv 0 -1 1\nv 0 0 2\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  MeshSceneSpec spec;
  spec.path = (dir / "fin.obj").string();
  spec.missions = {{{5, 5, 1}, {6, 6, 1}}};
  const std::string fin = error_of([&] { load_mesh_scene(spec, 0); });
  EXPECT_NE(fin.find("mesh scene '" + spec.path + "': SceneGeometry.mesh is not manifold"), std::string::npos) << fin;
  fs::remove_all(dir);
}

TEST(MeshScene, DirectoriesMissionsAndValidation) {
  const fs::path dir = temp_dir("scenes");
  const std::string box =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  write_text(dir / "b.obj", box);
  write_text(dir / "a.obj", box);
  write_text(dir / "readme.md", "not a mesh\n");
  MeshSceneSpec spec;
  spec.path = dir.string();
  spec.import.unit_m = 2.0;  // a 2 m cube
  spec.missions = {{{-3, 0.5, 1}, {5, 0.5, 1}}, {{0.5, -3, 1}, {0.5, 5, 1.5}}, {{-1, -1, 3}, {3, 3, 3}}};
  ASSERT_NO_THROW(spec.validate());
  const std::vector<std::string> files = mesh_scene_files(spec);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(fs::path(files[0]).filename(), "a.obj");
  EXPECT_EQ(mesh_scene_count(spec), 6u);
  EXPECT_EQ(validate_mesh_scenes(spec), 6u);
  const Forest f = load_mesh_scene(spec, 4);  // file 1, mission 1
  EXPECT_EQ(f.mission.start, spec.missions[1].start);
  EXPECT_EQ(f.geometry.mesh.triangles.size(), 12u);
  EXPECT_EQ(f.geometry.ground.z0, 0.0);
  // The xy box of the 2 m cube, start (0.5, -3) and goal (0.5, 5), plus 5 m.
  EXPECT_EQ(f.mission.area_min, Eigen::Vector2d(0 - 5.0, -3 - 5.0));
  EXPECT_EQ(f.mission.area_max, Eigen::Vector2d(2 + 5.0, 5 + 5.0));
  const GroundTruth gt(f.geometry);
  EXPECT_NEAR(gt.clearance({1, 1, 3}), 1.0, 1e-9);  // above the cube's top at z = 2
  EXPECT_EQ(gt.clearance({1, 1, 1}), 0.0);          // inside it
  EXPECT_NE(error_of([&] { load_mesh_scene(spec, 6); }).find("index 6 >= scene count 6"), std::string::npos);
  // A start inside the mesh, a goal under the ground, an empty path, no missions.
  MeshSceneSpec bad = spec;
  bad.missions[2].start = {1, 1, 1};
  EXPECT_NE(error_of([&] { validate_mesh_scenes(bad); })
                .find("MeshSceneSpec.missions[2].start (1, 1, 1) is inside or on the mesh"),
            std::string::npos);
  bad = spec;
  bad.missions[0].goal.z() = -1;
  EXPECT_NE(error_of([&] { bad.validate(); }).find("MeshSceneSpec.missions[0].goal[2] must be above the ground"),
            std::string::npos);
  bad = spec;
  bad.path = "";
  EXPECT_NE(error_of([&] { bad.validate(); }).find("MeshSceneSpec.path must name"), std::string::npos);
  bad = spec;
  bad.missions.clear();
  EXPECT_NE(error_of([&] { bad.validate(); }).find("MeshSceneSpec.missions must hold 1 to 10000 start/goal pairs, got 0"),
            std::string::npos);
  bad = spec;
  bad.missions[1].goal = bad.missions[1].start = {0.5, -0.25, 2.0};
  EXPECT_NE(error_of([&] { bad.validate(); })
                .find("MeshSceneSpec.missions[1].goal must differ from MeshSceneSpec.missions[1].start, got (0.5, -0.25, 2)"),
            std::string::npos);
  bad = spec;
  bad.path = (dir / "nothing").string();
  EXPECT_NE(error_of([&] { mesh_scene_files(bad); }).find("does not exist"), std::string::npos);
  fs::remove(dir / "a.obj");
  fs::remove(dir / "b.obj");
  EXPECT_NE(error_of([&] { mesh_scene_files(spec); }).find("is a directory without mesh files"), std::string::npos);
  fs::remove_all(dir);
}

// --- an analytic forest, exported and re-imported --------------------------

struct Roundtrip {
  Forest analytic;
  Forest mesh;
  double tessellation = 0;  // Hausdorff bound between the solids [m]
};

/// Hausdorff bound between the analytic solids and their meshes by
/// obj_export (circumscribed: the farthest mesh points are the vertices, at
/// r / cos(pi / sides) for a frustum, within r / cos(pi / slices + pi /
/// stacks) for a sphere), plus the file's 1e-6 m rounding and float
/// rounding of the vertices.
double tessellation_bound(const Forest& f, const ObjOptions& o) {
  double e = 0;
  for (const Cone& c : f.geometry.cones)
    e = std::max(e, std::max(c.ra, c.rb) * (1 / std::cos(kPi / o.cone_sides) - 1));
  for (const Sphere& s : f.geometry.spheres)
    e = std::max(e, s.radius * (1 / std::cos(kPi / o.sphere_slices + kPi / o.sphere_stacks) - 1));
  return e + 1e-5;
}

Roundtrip roundtrip(const fs::path& dir, std::uint64_t seed) {
  ForestSpec spec = ForestSpec::preset("medium");
  spec.length = 20;
  spec.goal_distance = 15;
  spec.bush_density = 0.03;
  Roundtrip r;
  r.analytic = generate_forest(spec, seed);
  ObjOptions o;
  o.ground = false;  // the mesh scene's own analytic ground
  o.cone_sides = 48;
  o.sphere_slices = 48;
  o.sphere_stacks = 32;
  const fs::path file = dir / ("forest_" + std::to_string(seed) + ".obj");
  write_obj(r.analytic, file.string(), o);
  MeshSceneSpec ms;
  ms.path = file.string();
  ms.ground_z = r.analytic.geometry.ground.z0;
  ms.missions = {{r.analytic.mission.start, r.analytic.mission.goal}};
  r.mesh = load_mesh_scene(ms, 0);
  r.tessellation = tessellation_bound(r.analytic, o);
  return r;
}

TEST(MeshRoundtrip, ExportedForestRendersTheSameDepthImages) {
  const fs::path dir = temp_dir("render");
  const Roundtrip r = roundtrip(dir, 3);
  ASSERT_GT(r.analytic.geometry.spheres.size(), 0u);
  ASSERT_GT(r.analytic.geometry.cones.size(), 20u);
  const EmbreeDevice device;
  const EmbreeScene a(r.analytic.geometry, device), m(r.mesh.geometry, device);
  EXPECT_GT(m.mesh_triangle_count(), 1000u);
  const GroundTruth gt_a(r.analytic.geometry), gt_m(r.mesh.geometry);
  DepthCameraSpec cs;
  cs.intrinsics.width = 160;
  cs.intrinsics.height = 120;
  cs.intrinsics.fx = cs.intrinsics.fy = 96.5;
  cs.intrinsics.cx = 80;
  cs.intrinsics.cy = 60;
  DepthCamera cam(cs);
  const double eps = r.tessellation;
  long pixels = 0, returns = 0, close = 0;
  Rng rng(5);
  for (int k = 0; k < 12; ++k) {
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = Eigen::Vector3d(rng.uniform(0, 12), rng.uniform(-3, 3), rng.uniform(0.8, 2.5));
    X_WB.linear() = (Eigen::AngleAxisd(rng.uniform(-0.6, 0.6), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(rng.uniform(-0.3, 0.3), Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(rng.uniform(-0.3, 0.3), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    if (gt_a.clearance(X_WB.translation()) < 0.3) continue;
    const DepthImage ia = cam.render(a, X_WB, 0), im = cam.render(m, X_WB, 0);
    const Eigen::Isometry3d X_WC = cam.camera_pose(X_WB);
    const auto point = [&](int u, int v, double z) {
      const Eigen::Vector3d ray((u + 0.5 - cs.intrinsics.cx) / cs.intrinsics.fx,
                                (v + 0.5 - cs.intrinsics.cy) / cs.intrinsics.fy, 1.0);
      return Eigen::Vector3d(X_WC * (z * ray));
    };
    for (int v = 0; v < ia.height; ++v)
      for (int u = 0; u < ia.width; ++u) {
        ++pixels;
        const double za = ia.depth_m(u, v), zm = im.depth_m(u, v);
        if (za == 0 && zm == 0) {
          ++close;
          continue;
        }
        if (std::abs(za - zm) <= eps + 1e-3) ++close;
        if (za == 0 || zm == 0) continue;
        ++returns;
        // Every surface either camera sees lies on the other's within the
        // tessellation error (+ the mm rounding of the depth along the ray).
        const double slack = eps + 1e-3 * point(u, v, 1.0).norm() + 1e-4;
        EXPECT_LE(gt_a.clearance(point(u, v, zm)), slack) << "mesh pixel " << u << "," << v << " frame " << k;
        EXPECT_LE(gt_m.clearance(point(u, v, za)), slack) << "analytic pixel " << u << "," << v << " frame " << k;
      }
  }
  std::printf("[ info ] %ld pixels, %ld with both returns, %.4f within eps = %.4f m\n", pixels, returns,
              static_cast<double>(close) / pixels, eps);
  EXPECT_GT(returns, pixels / 2);
  // Depths differ by more than the tessellation error only at silhouettes
  // (a ray that grazes one and misses the other).
  EXPECT_GT(static_cast<double>(close) / pixels, 0.99) << close << " of " << pixels;
  fs::remove_all(dir);
}

TEST(MeshRoundtrip, ExportedForestHasTheSameCollisionsAlongScriptedPaths) {
  const fs::path dir = temp_dir("flight");
  const Roundtrip r = roundtrip(dir, 4);
  const GroundTruth gt_a(r.analytic.geometry), gt_m(r.mesh.geometry);
  const double eps = r.tessellation, tol = 1e-3;
  Rng rng(9);
  int both = 0, neither = 0, differ = 0;
  for (int n = 0; n < 300; ++n) {
    // A weaving flight across the forest at 1-5 m/s for 4 s.
    const Eigen::Vector3d p0(rng.uniform(0, 4), rng.uniform(-5, 5), rng.uniform(0.6, 2.5));
    const Eigen::Vector3d v(rng.uniform(1, 5), rng.uniform(-1, 1), rng.uniform(-0.2, 0.2));
    const Eigen::Vector3d amp(0.3, rng.uniform(0, 1.5), 0.3), w(1.1, rng.uniform(0.5, 3), 0.7);
    const auto path = [&](double t) -> Eigen::Vector3d {
      return p0 + v * t + amp.cwiseProduct((w * t).array().sin().matrix());
    };
    const double vmax = v.norm() + amp.cwiseProduct(w).norm(), radius = rng.uniform(0.1, 0.5);
    if (gt_a.clearance(path(0)) < radius + eps + 2 * tol) continue;
    const auto ta = gt_a.first_contact(path, 0, 4, vmax, radius), tm = gt_m.first_contact(path, 0, 4, vmax, radius);
    // |clearance_a - clearance_m| <= eps everywhere, so a contact of one is
    // a contact of the other's sphere grown by eps (and the 1 mm of the
    // sphere tracing), no later.
    if (ta) {
      const auto tm_grown = gt_m.first_contact(path, 0, 4, vmax, radius + eps + tol);
      ASSERT_TRUE(tm_grown.has_value()) << n;
      EXPECT_LE(*tm_grown, *ta + 1e-12) << n;
    }
    if (tm) {
      const auto ta_grown = gt_a.first_contact(path, 0, 4, vmax, radius + eps + tol);
      ASSERT_TRUE(ta_grown.has_value()) << n;
      EXPECT_LE(*ta_grown, *tm + 1e-12) << n;
    }
    if (ta && tm) {
      ++both;
      EXPECT_LE((path(*ta) - path(*tm)).norm(), 0.5) << n;
    } else if (!ta && !tm) {
      ++neither;
    } else {
      ++differ;
    }
  }
  std::printf("[ info ] eps %.4f m: %d paths collide in both, %d in neither, %d in one\n", eps, both, neither, differ);
  EXPECT_GT(both, 30);
  EXPECT_GT(neither, 30);
  EXPECT_LE(differ, (both + neither) / 50) << both << " both, " << neither << " neither";
  fs::remove_all(dir);
}

TEST(MeshRoundtrip, AMeshSceneExportsItsTrianglesAsRendered) {
  // The shipped yard (y up, cm) loaded as a scene, written by write_obj and
  // read back in metres, z up: the same triangles at float precision (to the
  // 1 um the OBJ is written with), plus the two of the flat ground.
  const fs::path dir = temp_dir("export");
  MeshSceneSpec spec;
  spec.path = std::string(RAPPIDS_TEST_SOURCE_DIR) + "/bench/suites/meshes/yard.obj";
  spec.import.unit_m = 0.01;
  spec.import.up = UpAxis::kY;
  spec.ground_z = -0.25;
  spec.missions = {MeshMission{{0, 0, 1.5}, {30, 0, 1.5}}};
  const Forest f = load_mesh_scene(spec, 0);
  const fs::path file = dir / "yard_scene.obj";
  write_obj(f, file.string());
  const TriangleMesh back = import_mesh(file.string());
  const TriangleMesh& m = f.geometry.mesh;
  ASSERT_EQ(back.triangles.size(), m.triangles.size() + 2);
  // Assimp may reorder the objects: match each triangle (any rotation of its
  // corners, same winding) to one read back, within the OBJ's 1 um and one
  // float step at 35 m.
  const double tol = 1e-6 + 4e-6;
  const auto corner = [](const TriangleMesh& mm, std::size_t t, int k) -> Eigen::Vector3d {
    return mm.vertices[mm.triangles[t][k % 3]].cast<float>().cast<double>();
  };
  std::vector<bool> used(back.triangles.size(), false);
  std::size_t matched = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    for (std::size_t u = 0; u < back.triangles.size(); ++u) {
      if (used[u]) continue;
      bool same = false;
      for (int rot = 0; rot < 3 && !same; ++rot)
        same = (corner(back, u, rot) - corner(m, t, 0)).norm() <= tol &&
               (corner(back, u, rot + 1) - corner(m, t, 1)).norm() <= tol &&
               (corner(back, u, rot + 2) - corner(m, t, 2)).norm() <= tol;
      if (same) {
        used[u] = true;
        ++matched;
        break;
      }
    }
  }
  EXPECT_EQ(matched, m.triangles.size());
  for (std::size_t u = 0; u < back.triangles.size(); ++u) {
    if (used[u]) continue;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(corner(back, u, k).z(), -0.25);  // the ground quad
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rappids
