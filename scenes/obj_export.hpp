#pragma once
// Wavefront OBJ export of a Forest (opens in MeshLab and Blender) that is
// the world the renderer casts rays into, as nearly as triangles can be:
// each tree as one object ("o tree_<index>") of frustums with both caps,
// bushes as UV spheres ("o bush_<k>"), a mesh scene's triangles ("o mesh",
// its vertices rounded to float as Embree renders them, written to 1 um)
// and the ground ("o ground"). The
// meshes of the shapes are circumscribed: every face lies on or outside the
// analytic surface (a frustum's sides are tangent to it along a line, a
// sphere's faces touch it at most), so the mesh holds the solid and no
// exported vertex is inside it; the excess is at most r (1/cos(pi/sides) - 1)
// for a frustum. The ground is what is rendered: a rough ground's height
// field plus skirts continuing the clamped edge heights kGroundSkirtLength
// (1 km) outward, as EmbreeScene builds them; a flat ground (an infinite
// plane to the renderer) a quad over the area plus that margin. Triangles
// are wound counter-clockwise seen from outside; every frustum and sphere
// mesh is closed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenes/forest.hpp"
#include "scenes/ground_extent.hpp"
#include "scenes/triangle_mesh.hpp"

namespace rappids {

struct ObjOptions {
  int cone_sides = 20;            ///< polygon sides of a frustum, >= 3
  int sphere_slices = 16;         ///< UV sphere longitudes, >= 3
  int sphere_stacks = 10;         ///< UV sphere latitudes, >= 2
  double flat_ground_margin = kGroundSkirtLength;  ///< the flat ground quad extends this far beyond the area [m], >= 0
  bool ground = true;             ///< write the ground
  void validate() const;          ///< std::invalid_argument naming the field
};

/// Appends a frustum: `sides` vertices on each end circle's circumscribed
/// polygon (radius r / cos(pi / sides), so the flat sides are tangent to
/// the surface), the two cap centres, 2*sides lateral and 2*sides cap
/// triangles.
void append_cone_mesh(const Cone& cone, int sides, TriangleMesh& mesh);
/// Appends a UV sphere scaled so that its nearest face is tangent to the
/// sphere (every face on or outside it).
void append_sphere_mesh(const Sphere& sphere, int slices, int stacks, TriangleMesh& mesh);
/// Appends the ground (see the file comment); `margin` applies to flat
/// ground, a rough one always gets kGroundSkirtLength skirts.
void append_ground_mesh(const Forest& forest, double margin, TriangleMesh& mesh);

/// Writes the OBJ through a temporary file renamed into place, so an
/// existing file is only replaced by a complete one. Throws
/// std::runtime_error naming the path if it cannot write, and
/// std::invalid_argument for bad options.
void write_obj(const Forest& forest, const std::string& path, const ObjOptions& options = {});

}  // namespace rappids
