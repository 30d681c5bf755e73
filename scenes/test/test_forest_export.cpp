// OBJ export (meshes closed, outward, on the exact surfaces; the file parses
// back) and the top-down map (colours where the shapes are).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "scenes/forest_generator.hpp"
#include "scenes/ground_extent.hpp"
#include "scenes/obj_export.hpp"
#include "scenes/shape_distance.hpp"
#include "scenes/top_down_map.hpp"

namespace rappids {
namespace {

constexpr double kPi = 3.141592653589793;

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("rappids_" + name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Every undirected edge in exactly two triangles, traversed in opposite
// directions (closed and consistently oriented); returns the signed volume.
double check_closed_and_volume(const TriangleMesh& m, std::uint32_t first_vertex = 0) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  double volume = 0.0;
  for (const auto& t : m.triangles) {
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
    const Eigen::Vector3d a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    volume += a.dot(b.cross(c)) / 6.0;
  }
  for (const auto& [edge, n] : directed) {
    EXPECT_EQ(n, 1) << "edge used twice in one direction";
    const auto it = directed.find({edge.second, edge.first});
    EXPECT_TRUE(it != directed.end() && it->second == 1) << "open edge " << edge.first << "-" << edge.second;
  }
  (void)first_vertex;
  return volume;
}

/// Whether p is strictly inside the frustum's solid by more than tol (in
/// its meridian half-plane: 0 < s < L and r < r(s)).
bool strictly_inside(const Cone& c, const Eigen::Vector3d& p, double tol) {
  const PreparedCone pc(c);
  const Eigen::Vector3d w = p - pc.a;
  const double s = w.dot(pc.u), r = (w - s * pc.u).norm();
  const double radius = pc.ra + (pc.rb - pc.ra) * s / pc.length;
  return s > tol && s < pc.length - tol && r < radius - tol;
}

/// Points spread over each face: its vertices and an 8 x 8 barycentric grid.
template <class F>
void for_face_points(const TriangleMesh& m, F&& f) {
  for (const auto& t : m.triangles)
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; i + j <= 8; ++j)
        f(m.vertices[t[0]] + (i / 8.0) * (m.vertices[t[1]] - m.vertices[t[0]]) +
          (j / 8.0) * (m.vertices[t[2]] - m.vertices[t[0]]));
}

TEST(ObjExport, ConeMeshIsClosedOutwardAndHoldsTheSolid) {
  const Cone c{{1, 2, 0.5}, {1.5, 2.2, 4.0}, 0.3, 0.12};
  for (int sides : {3, 7, 20}) {
    TriangleMesh m;
    append_cone_mesh(c, sides, m);
    EXPECT_EQ(m.vertices.size(), 2u * sides + 2);
    EXPECT_EQ(m.triangles.size(), 4u * sides);
    // Every vertex and every point of every face is on or outside the
    // analytic surface (none strictly inside), and no farther out than the
    // circumscribed polygon's vertices.
    const double excess = std::max(c.ra, c.rb) * (1 / std::cos(kPi / sides) - 1);
    for (const auto& v : m.vertices) {
      EXPECT_FALSE(strictly_inside(c, v, 1e-12));
      EXPECT_LE(cone_distance(c, v), excess + 1e-12);
    }
    int face_points = 0;
    for_face_points(m, [&](const Eigen::Vector3d& p) {
      ++face_points;
      EXPECT_FALSE(strictly_inside(c, p, 1e-12)) << p.transpose();
    });
    EXPECT_GT(face_points, 100);
    // The lateral faces are tangent: each face's midpoint of a rim edge is on the surface.
    for (int end = 0; end < 2; ++end) {
      const Eigen::Vector3d mid = 0.5 * (m.vertices[end * sides] + m.vertices[end * sides + 1]);
      EXPECT_NEAR(cone_distance(c, mid + 1e-9 * (mid - (end == 0 ? c.a : c.b)).normalized()), 1e-9, 1e-10);
    }
    // A frustum of regular n-gons of circumradius R = r / cos(pi/n):
    // V = (n/2) sin(2 pi/n) L/3 (Ra^2 + Ra Rb + Rb^2).
    const double L = (c.b - c.a).norm(), k = 1 / std::cos(kPi / sides);
    const double Ra = k * c.ra, Rb = k * c.rb;
    const double v = 0.5 * sides * std::sin(2 * kPi / sides) * L / 3.0 * (Ra * Ra + Ra * Rb + Rb * Rb);
    EXPECT_NEAR(check_closed_and_volume(m), v, 1e-9 * v);  // positive: outward faces
  }
}

TEST(ObjExport, SphereMeshIsClosedOutwardAndHoldsTheSphere) {
  const Sphere s{{-3, 1, 2}, 0.7};
  for (const auto& [slices, stacks] : {std::pair{16, 10}, std::pair{5, 3}, std::pair{48, 32}}) {
    TriangleMesh m;
    append_sphere_mesh(s, slices, stacks, m);
    for (const auto& v : m.vertices) EXPECT_GE((v - s.center).norm(), s.radius - 1e-12);
    // Every face on or outside the sphere, the nearest one tangent to it.
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& t : m.triangles)
      nearest = std::min(nearest, point_triangle_distance(s.center, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]));
    EXPECT_GE(nearest, s.radius * (1 - 1e-12)) << slices << "x" << stacks;
    EXPECT_LE(nearest, s.radius * (1 + 1e-9)) << slices << "x" << stacks;
    const double vol = check_closed_and_volume(m), exact = 4.0 / 3.0 * kPi * std::pow(s.radius, 3);
    EXPECT_GT(vol, exact);
  }
}

TEST(ObjExport, GroundMeshIsTheRenderedGround) {
  ForestSpec spec;
  spec.rough_ground = true;
  spec.ground_roughness = 0.3;
  const Forest f = generate_forest(spec, 9);
  TriangleMesh m;
  append_ground_mesh(f, 0.0, m);
  const Ground& g = f.geometry.ground;
  // The height field plus the skirt ring, as EmbreeScene renders it.
  EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(g.nx + 2) * (g.ny + 2));
  EXPECT_EQ(m.triangles.size(), 2u * (g.nx + 1) * (g.ny + 1));
  Eigen::Vector2d lo = m.vertices[0].head<2>(), hi = lo;
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v.head<2>());
    hi = hi.cwiseMax(v.head<2>());
    EXPECT_NEAR(v.z(), g.height(v.x(), v.y()), 1e-12);  // the skirts carry the clamped heights
  }
  EXPECT_EQ(lo, g.origin - Eigen::Vector2d::Constant(kGroundSkirtLength));
  EXPECT_NEAR(hi.x(), g.origin.x() + g.cell * (g.nx - 1) + kGroundSkirtLength, 1e-9);
  EXPECT_NEAR(hi.y(), g.origin.y() + g.cell * (g.ny - 1) + kGroundSkirtLength, 1e-9);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    // Same diagonal as Ground::height: the triangle's centroid lies on the surface.
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    ASSERT_NEAR(centroid.z(), g.height(centroid.x(), centroid.y()), 1e-9);
    EXPECT_GT((b - a).cross(c - a).z(), 0.0);  // facing up
  }
  // A flat ground reaches as far beyond the area by default (rendered, it is the whole plane).
  const Forest flat_forest = generate_forest(ForestSpec{}, 1);
  TriangleMesh flat;
  append_ground_mesh(flat_forest, ObjOptions{}.flat_ground_margin, flat);
  ASSERT_EQ(flat.vertices.size(), 4u);
  EXPECT_EQ(flat.vertices[0], Eigen::Vector3d(-kGroundSkirtLength, -10 - kGroundSkirtLength, 0));
  EXPECT_EQ(flat.vertices[2], Eigen::Vector3d(40 + kGroundSkirtLength, 10 + kGroundSkirtLength, 0));
}

TEST(ObjExport, EveryExportedVertexIsOnOrOutsideTheAnalyticSurface) {
  // The written file, read back object by object: each tree's vertices
  // judged against their own frustum, each bush's against its sphere, the
  // ground's against Ground::height (to the file's 1e-6 m rounding).
  ForestSpec spec;
  spec.bush_density = 0.05;
  spec.rough_ground = true;
  const Forest f = generate_forest(spec, 4);
  ASSERT_GT(f.geometry.spheres.size(), 0u);
  const auto path = (temp_dir("obj_outside") / "scene.obj").string();
  const ObjOptions opt;
  write_obj(f, path, opt);
  std::ifstream in(path);
  std::string line, object;
  std::size_t index_in_object = 0, checked = 0, ground_vertices = 0, trees_checked = 0;
  const std::size_t per_cone = 2 * static_cast<std::size_t>(opt.cone_sides) + 2;
  const double tol = 2e-6;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  while (std::getline(in, line)) {
    if (line.rfind("o ", 0) == 0) {
      object = line.substr(2);
      index_in_object = 0;
      if (object.rfind("tree_", 0) == 0) ++trees_checked;
      continue;
    }
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream is(line.substr(2));
    Eigen::Vector3d v;
    is >> v.x() >> v.y() >> v.z();
    const std::size_t k = index_in_object++;
    ++checked;
    if (object.rfind("tree_", 0) == 0) {
      // "tree_<TreeInfo::index>": the generator's index, not the position
      // in f.trees (trees too near the start or goal are left out).
      const std::uint32_t index = static_cast<std::uint32_t>(std::stoul(object.substr(5)));
      const auto it = std::find_if(f.trees.begin(), f.trees.end(), [&](const TreeInfo& t) { return t.index == index; });
      ASSERT_NE(it, f.trees.end()) << object;
      const TreeInfo& t = *it;
      ASSERT_LT(k / per_cone, t.cone_count) << object << " vertex " << k;
      const Cone& c = f.geometry.cones[t.first_cone + k / per_cone];
      EXPECT_FALSE(strictly_inside(c, v, tol)) << object << " vertex " << k;
    } else if (object.rfind("bush_", 0) == 0) {
      const Sphere& s = f.geometry.spheres[std::stoul(object.substr(5))];
      EXPECT_GE((v - s.center).norm(), s.radius - tol) << object << " vertex " << k;
    } else if (object == "ground") {
      ++ground_vertices;
      EXPECT_NEAR(v.z(), f.geometry.ground.height(v.x(), v.y()), tol);
      lo = lo.cwiseMin(v.head<2>());
      hi = hi.cwiseMax(v.head<2>());
    } else {
      ADD_FAILURE() << "unexpected object " << object;
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_EQ(trees_checked, f.trees.size());
  // The ground reaches as far as the rendered one (grid plus skirts).
  const Ground& g = f.geometry.ground;
  EXPECT_EQ(ground_vertices, static_cast<std::size_t>(g.nx + 2) * (g.ny + 2));
  EXPECT_NEAR(lo.x(), g.origin.x() - kGroundSkirtLength, tol);
  EXPECT_NEAR(hi.y(), g.origin.y() + g.cell * (g.ny - 1) + kGroundSkirtLength, tol);
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

TEST(ObjExport, FileParsesBack) {
  ForestSpec spec;
  spec.bush_density = 0.05;
  const Forest f = generate_forest(spec, 4);
  const auto path = (temp_dir("obj") / "scene.obj").string();
  ObjOptions opt;
  opt.cone_sides = 12;
  write_obj(f, path, opt);
  std::ifstream in(path);
  ASSERT_TRUE(in.good());
  std::size_t vertices = 0, faces = 0, trees = 0, bushes = 0, ground = 0;
  std::string line;
  bool indices_ok = true;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (const auto& l : lines) {
    std::istringstream is(l);
    std::string tag;
    is >> tag;
    if (tag == "v") {
      double x, y, z;
      EXPECT_TRUE(static_cast<bool>(is >> x >> y >> z)) << l;
      ++vertices;
    } else if (tag == "f") {
      long a, b, c;
      EXPECT_TRUE(static_cast<bool>(is >> a >> b >> c)) << l;
      // Faces only refer to vertices already defined.
      indices_ok = indices_ok && a >= 1 && b >= 1 && c >= 1 && a <= static_cast<long>(vertices) &&
                   b <= static_cast<long>(vertices) && c <= static_cast<long>(vertices);
      ++faces;
    } else if (tag == "o") {
      std::string name;
      is >> name;
      trees += name.rfind("tree_", 0) == 0;
      bushes += name.rfind("bush_", 0) == 0;
      ground += name == "ground";
    }
  }
  EXPECT_TRUE(indices_ok);
  EXPECT_EQ(trees, f.trees.size());
  EXPECT_EQ(bushes, f.geometry.spheres.size());
  ASSERT_GT(bushes, 0u);
  EXPECT_EQ(ground, 1u);
  const std::size_t sv = static_cast<std::size_t>(opt.sphere_slices) * (opt.sphere_stacks - 1) + 2;
  EXPECT_EQ(vertices, f.geometry.cones.size() * (2 * 12 + 2) + f.geometry.spheres.size() * sv + 4);  // flat ground: a quad
  EXPECT_EQ(faces, f.geometry.cones.size() * 4 * 12 + f.geometry.spheres.size() * 2 * opt.sphere_slices * (opt.sphere_stacks - 1) + 2);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

TEST(ObjExport, UnwritablePathNamesIt) {
  const std::string path = "/nonexistent_rappids_dir/sub/scene.obj";
  try {
    write_obj(Forest{}, path);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  ObjOptions bad;
  bad.cone_sides = 2;
  EXPECT_THROW(write_obj(Forest{}, "/tmp/x.obj", bad), std::invalid_argument);
}

TEST(TopDownMap, ColoursWhereTheShapesAre) {
  Forest f;
  f.mission.area_min = Eigen::Vector2d(0, -10);
  f.mission.area_max = Eigen::Vector2d(40, 10);
  f.mission.start = Eigen::Vector3d(0, 0, 1);
  f.mission.goal = Eigen::Vector3d(30, 0, 1);
  f.geometry.cones.push_back(Cone{{10, 3, -0.5}, {10, 3, 12}, 0.3, 0.2});   // vertical trunk
  f.geometry.cones.push_back(Cone{{10, 3.05, 2}, {13, 3.05, 2.5}, 0.05, 0.03});  // horizontal-ish branch along +x
  f.trees.push_back(TreeInfo{0, {10, 3}, 0, 2});
  f.geometry.spheres.push_back(Sphere{{20, -4, 0.3}, 0.6});
  TopDownMapOptions opt;
  opt.pixels_per_metre = 10;
  opt.margin = 2;
  const std::vector<Eigen::Vector3d> path = {{0, 0, 1}, {15, 8, 1}, {30, 0, 1}};
  const TopDownMap map = top_down_map(f, opt, path);
  EXPECT_EQ(map.image.width, 440);
  EXPECT_EQ(map.image.height, 240);
  const auto colour_at = [&](double x, double y) {
    const Eigen::Vector2d px = map.to_pixel({x, y});
    return map.image.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
  };
  EXPECT_EQ(colour_at(10.05, 3.05), MapColours::kTrunk);
  EXPECT_EQ(colour_at(10.05, 3.45), MapColours::kGround);  // beyond the trunk radius 0.3
  EXPECT_EQ(colour_at(12.0, 3.05), MapColours::kBranch);
  EXPECT_EQ(colour_at(12.0, 3.25), MapColours::kGround);
  EXPECT_EQ(colour_at(20.05, -4.05), MapColours::kBush);
  EXPECT_EQ(colour_at(0.05, 0.05), MapColours::kStart);
  EXPECT_EQ(colour_at(30.05, 0.05), MapColours::kGoal);
  EXPECT_EQ(colour_at(31.5, 0.05), MapColours::kClearing);
  EXPECT_EQ(colour_at(35.05, -5.05), MapColours::kGround);
  EXPECT_EQ(colour_at(-1.5, -8.05), MapColours::kOutside);
  EXPECT_EQ(colour_at(7.5, 4.0), MapColours::kPath);  // on the segment (0,0)-(15,8)
  // Pixel mapping round trip, and the PNG is written.
  const Eigen::Vector2d px = map.to_pixel(map.pixel_centre(17, 33));
  EXPECT_NEAR(px.x(), 17.5, 1e-9);
  EXPECT_NEAR(px.y(), 33.5, 1e-9);
  const auto file = (temp_dir("map") / "map.png").string();
  write_map_png(map, file);
  std::ifstream in(file, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::filesystem::remove_all(std::filesystem::path(file).parent_path());
  opt.pixels_per_metre = -1;
  EXPECT_THROW(top_down_map(f, opt), std::invalid_argument);
}

TEST(ObjAndMapOptions, MessagesGiveFieldRequirementAndShortestValue) {
  auto message = [](const auto& options) {
    try {
      options.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  ObjOptions obj;
  obj.cone_sides = 200000;
  EXPECT_EQ(message(obj), "ObjOptions.cone_sides must be in [3, 100000], got 200000");  // never "1e+05"
  obj = ObjOptions{};
  obj.flat_ground_margin = -0.5;
  EXPECT_EQ(message(obj), "ObjOptions.flat_ground_margin must be finite and >= 0, got -0.5");
  TopDownMapOptions map;
  map.margin = -0.25;
  EXPECT_EQ(message(map), "TopDownMapOptions.margin must be finite and >= 0, got -0.25");  // never "-0.250000"
  map = TopDownMapOptions{};
  map.pixels_per_metre = 1e6;
  try {
    top_down_map(Forest{}, map);
    ADD_FAILURE() << "a 1e6 px/m map accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("TopDownMapOptions.pixels_per_metre must give a map of 1 to 1e8 pixels (it would have ", 0),
              0u)
        << what;
    EXPECT_NE(what.find("), got 1e+06"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rappids
