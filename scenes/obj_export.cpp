#include "scenes/obj_export.hpp"

#include "scenes/check.hpp"
#include "scenes/ground_extent.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <Eigen/Geometry>

namespace rappids {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kPi = 3.141592653589793;

std::uint32_t index_of_next(const TriangleMesh& m) { return static_cast<std::uint32_t>(m.vertices.size()); }

/// Writes the mesh's vertices and faces; `base` is the number of vertices
/// written before (OBJ indices are global and 1-based).
void write_mesh(std::FILE* out, const TriangleMesh& m, std::uint64_t base) {
  for (const auto& v : m.vertices) std::fprintf(out, "v %.6f %.6f %.6f\n", v.x(), v.y(), v.z());
  for (const auto& t : m.triangles)
    std::fprintf(out, "f %llu %llu %llu\n", static_cast<unsigned long long>(base + t[0] + 1),
                 static_cast<unsigned long long>(base + t[1] + 1), static_cast<unsigned long long>(base + t[2] + 1));
}

}  // namespace

void ObjOptions::validate() const {
  check::in_range("ObjOptions.cone_sides", cone_sides, 3, 100000);
  check::in_range("ObjOptions.sphere_slices", sphere_slices, 3, 100000);
  check::in_range("ObjOptions.sphere_stacks", sphere_stacks, 2, 100000);
  check::non_negative("ObjOptions.flat_ground_margin", flat_ground_margin);
}

void append_cone_mesh(const Cone& cone, int sides, TriangleMesh& mesh) {
  const Eigen::Vector3d u = (cone.b - cone.a).normalized();
  const Eigen::Vector3d helper = std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = u.cross(helper).normalized();
  const Eigen::Vector3d e2 = u.cross(e1);  // (e1, e2, u) right-handed
  const std::uint32_t base = index_of_next(mesh);
  const auto n = static_cast<std::uint32_t>(sides);
  const double circumscribe = 1.0 / std::cos(kPi / sides);
  for (int end = 0; end < 2; ++end) {
    const Eigen::Vector3d& c = end == 0 ? cone.a : cone.b;
    const double r = (end == 0 ? cone.ra : cone.rb) * circumscribe;
    for (int i = 0; i < sides; ++i) {
      const double th = kTwoPi * i / sides;
      mesh.vertices.push_back(c + r * (std::cos(th) * e1 + std::sin(th) * e2));
    }
  }
  const std::uint32_t ca = base + 2 * n, cb = ca + 1;
  mesh.vertices.push_back(cone.a);
  mesh.vertices.push_back(cone.b);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    const std::uint32_t ai = base + i, aj = base + j, bi = base + n + i, bj = base + n + j;
    mesh.triangles.push_back({ai, aj, bj});
    mesh.triangles.push_back({ai, bj, bi});
    mesh.triangles.push_back({ca, aj, ai});  // cap at a faces -u
    mesh.triangles.push_back({cb, bi, bj});  // cap at b faces +u
  }
}

namespace {

/// The UV sphere of radius 1 about the origin, vertices on the sphere.
TriangleMesh unit_uv_sphere(int slices, int stacks) {
  TriangleMesh m;
  const auto ns = static_cast<std::uint32_t>(slices);
  m.vertices.push_back(Eigen::Vector3d::UnitZ());  // north pole
  for (int k = 1; k < stacks; ++k) {
    const double polar = kPi * k / stacks;
    for (int i = 0; i < slices; ++i) {
      const double az = kTwoPi * i / slices;
      m.vertices.push_back({std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az), std::cos(polar)});
    }
  }
  const std::uint32_t south = index_of_next(m);
  m.vertices.push_back(-Eigen::Vector3d::UnitZ());
  const auto ring = [&](int k, std::uint32_t i) { return 1 + static_cast<std::uint32_t>(k - 1) * ns + i % ns; };
  for (std::uint32_t i = 0; i < ns; ++i) {
    m.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
    for (int k = 1; k + 1 < stacks; ++k) {
      m.triangles.push_back({ring(k, i), ring(k + 1, i), ring(k + 1, i + 1)});
      m.triangles.push_back({ring(k, i), ring(k + 1, i + 1), ring(k, i + 1)});
    }
    m.triangles.push_back({south, ring(stacks - 1, i + 1), ring(stacks - 1, i)});
  }
  return m;
}

}  // namespace

void append_sphere_mesh(const Sphere& sphere, int slices, int stacks, TriangleMesh& mesh) {
  // The unit UV sphere's faces are the facets of a convex polyhedron around
  // the centre: scaled by 1 / (the nearest face plane's distance), the
  // nearest face touches the sphere and all others lie outside it.
  const TriangleMesh unit = unit_uv_sphere(slices, stacks);
  double nearest = 1.0;
  for (const auto& t : unit.triangles) {
    const Eigen::Vector3d a = unit.vertices[t[0]], b = unit.vertices[t[1]], c = unit.vertices[t[2]];
    nearest = std::min(nearest, std::abs(a.dot((b - a).cross(c - a).normalized())));
  }
  const double scale = sphere.radius / nearest;
  const std::uint32_t first = index_of_next(mesh);
  for (const Eigen::Vector3d& v : unit.vertices) mesh.vertices.push_back(sphere.center + scale * v);
  for (const auto& t : unit.triangles) mesh.triangles.push_back({first + t[0], first + t[1], first + t[2]});
}

void append_ground_mesh(const Forest& forest, double margin, TriangleMesh& mesh) {
  const Ground& g = forest.geometry.ground;
  const std::uint32_t base = index_of_next(mesh);
  if (!g.rough) {
    const Eigen::Vector2d lo = forest.mission.area_min.array() - margin, hi = forest.mission.area_max.array() + margin;
    mesh.vertices.push_back({lo.x(), lo.y(), g.z0});
    mesh.vertices.push_back({hi.x(), lo.y(), g.z0});
    mesh.vertices.push_back({hi.x(), hi.y(), g.z0});
    mesh.vertices.push_back({lo.x(), hi.y(), g.z0});
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangles.push_back({base, base + 2, base + 3});
    return;
  }
  // The height field plus one ring of skirt vertices kGroundSkirtLength
  // outside carrying the clamped edge heights, exactly as EmbreeScene
  // renders it (embree_scene.cpp, add_rough_ground).
  const int ex = g.nx + 2, ey = g.ny + 2;
  const double x_last = g.origin.x() + (g.nx - 1) * g.cell, y_last = g.origin.y() + (g.ny - 1) * g.cell;
  const auto coord = [](int e, int n, double origin, double last, double cell) {
    if (e == 0) return origin - kGroundSkirtLength;
    if (e == n + 1) return last + kGroundSkirtLength;
    return origin + (e - 1) * cell;
  };
  for (int j = 0; j < ey; ++j)
    for (int i = 0; i < ex; ++i)
      mesh.vertices.push_back({coord(i, g.nx, g.origin.x(), x_last, g.cell), coord(j, g.ny, g.origin.y(), y_last, g.cell),
                               g.vertex_height(std::clamp(i - 1, 0, g.nx - 1), std::clamp(j - 1, 0, g.ny - 1))});
  const auto v = [&](int i, int j) { return base + static_cast<std::uint32_t>(i + ex * j); };
  for (int j = 0; j + 1 < ey; ++j) {
    for (int i = 0; i + 1 < ex; ++i) {  // the diagonal (i, j)-(i+1, j+1), as Ground::height
      mesh.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      mesh.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  }
}

void write_obj(const Forest& forest, const std::string& path, const ObjOptions& options) {
  options.validate();
  const std::string tmp = path + ".tmp";
  std::FILE* out = std::fopen(tmp.c_str(), "w");
  if (!out) throw std::runtime_error("write_obj: cannot open '" + path + "' for writing");
  std::uint64_t written = 0;  // vertices so far
  TriangleMesh mesh;
  const auto flush = [&](const std::string& name) {
    std::fprintf(out, "o %s\n", name.c_str());
    write_mesh(out, mesh, written);
    written += mesh.vertices.size();
    mesh.vertices.clear();
    mesh.triangles.clear();
  };
  if (forest.geometry.mesh.empty())
    std::fprintf(out, "# rappids-bench forest: %zu trees, %zu cones, %zu bushes; metres, z up\n",
                 forest.trees.size(), forest.geometry.cones.size(), forest.geometry.spheres.size());
  else
    std::fprintf(out, "# rappids-bench mesh scene: %zu mesh triangles, %zu cones, %zu spheres; metres, z up\n",
                 forest.geometry.mesh.triangles.size(), forest.geometry.cones.size(), forest.geometry.spheres.size());
  std::vector<bool> in_tree(forest.geometry.cones.size(), false);
  for (const auto& t : forest.trees) {
    for (std::uint32_t c = t.first_cone; c < t.first_cone + t.cone_count && c < forest.geometry.cones.size(); ++c) {
      append_cone_mesh(forest.geometry.cones[c], options.cone_sides, mesh);
      in_tree[c] = true;
    }
    flush("tree_" + std::to_string(t.index));
  }
  for (std::size_t c = 0; c < forest.geometry.cones.size(); ++c) {  // cones not listed in any tree
    if (in_tree[c]) continue;
    append_cone_mesh(forest.geometry.cones[c], options.cone_sides, mesh);
    flush("cone_" + std::to_string(c));
  }
  for (std::size_t k = 0; k < forest.geometry.spheres.size(); ++k) {
    append_sphere_mesh(forest.geometry.spheres[k], options.sphere_slices, options.sphere_stacks, mesh);
    flush("bush_" + std::to_string(k));
  }
  if (!forest.geometry.mesh.empty()) {  // a mesh scene's triangles, at the float precision they are rendered at
    mesh = forest.geometry.mesh;
    for (Eigen::Vector3d& v : mesh.vertices) v = v.cast<float>().cast<double>();
    flush("mesh");
  }
  if (options.ground) {
    append_ground_mesh(forest, options.flat_ground_margin, mesh);
    flush("ground");
  }
  const bool ok = std::ferror(out) == 0;
  if (std::fclose(out) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("write_obj: error writing '" + path + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("write_obj: cannot write '" + path + "': " + ec.message());
  }
}

}  // namespace rappids
