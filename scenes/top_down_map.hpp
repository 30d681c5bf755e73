#pragma once
// A top-down RGB map of a scene (the paper's Fig. 8 style): ground, the
// area outline, clearings, a mesh scene's triangles, bushes, branch and
// trunk footprints, start (blue) and goal (green), and flight paths drawn on
// top. Image x = world +x (left to right), image up = world +y. It takes a
// Forest, i.e. a SceneGeometry and a Mission (a mesh scene,
// mesh_scene.hpp, is a Forest without trees), so every scene set draws the
// same way.
//
// Mesh triangles: a pixel is kMesh where the mesh is at flight heights
// (TopDownMap::band_z_lo .. band_z_hi: the start's and goal's heights
// widened by TopDownMapOptions::band_margin): a triangle's part inside the
// band projects onto the pixel's square (touching counts: every cell a
// triangle reaches, so a one-sided vertical wall shows as a line of cells),
// or the pixel's centre at the band's middle height is inside a closed
// component (a tall pillar's inside, which no triangle of the band
// reaches); else kMeshOther where a triangle's projection reaches the
// pixel at any height (an arch's lintel above the band, terrain below it).
// Exact for the vertices given (no sampling).
//
// Footprints are drawn as the union of each frustum's cross-section discs
// projected on xy without foreshortening: exact for vertical trunks, larger
// than the true shadow by at most the end radius at a tilted frustum's ends
// (a few cm for branches). This is a picture, not ground truth.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "scenes/forest.hpp"

namespace rappids {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

/// 8-bit RGB image, row-major, top row first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width*height*3 bytes

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill);
  Rgb at(int col, int row) const;
  void set(int col, int row, Rgb c);
};

struct TopDownMapOptions {
  double pixels_per_metre = 10.0;  ///< resolution [px/m], > 0
  double margin = 2.0;             ///< drawn beyond the area on every side [m], >= 0
  bool show_clearings = true;      ///< tint the clearing disks (needs clearing_radius)
  double clearing_radius = 2.0;    ///< radius of the tinted disks [m] (ForestSpec::clearing_radius)
  double band_margin = 1.0;        ///< the flight band for mesh triangles: start/goal heights -+ this [m], >= 0
  void validate() const;           ///< std::invalid_argument naming the field (also for > 1e8 pixels)
};

/// Colours used by the map (also what tests look for).
struct MapColours {
  static constexpr Rgb kGround{236, 228, 206};
  static constexpr Rgb kOutside{250, 250, 250};
  static constexpr Rgb kClearing{214, 232, 250};
  static constexpr Rgb kOutline{120, 120, 120};
  static constexpr Rgb kBush{110, 170, 80};
  static constexpr Rgb kBranch{160, 120, 70};
  static constexpr Rgb kTrunk{90, 55, 25};
  static constexpr Rgb kStart{30, 80, 220};
  static constexpr Rgb kGoal{30, 170, 60};
  static constexpr Rgb kPath{220, 30, 30};
  static constexpr Rgb kMesh{60, 60, 75};         ///< mesh triangles at flight heights
  static constexpr Rgb kMeshOther{185, 185, 200};  ///< mesh triangles only above or below them
};

/// The image and its world <-> pixel mapping.
struct TopDownMap {
  RgbImage image;
  Eigen::Vector2d top_left = Eigen::Vector2d::Zero();  ///< world (x, y) of the image's top-left corner [m]
  double pixels_per_metre = 10.0;
  double band_z_lo = 0.0, band_z_hi = 0.0;  ///< the flight band mesh triangles are drawn for [m, W]

  /// Continuous pixel coordinates (col, row) of a world xy.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& xy) const {
    return {(xy.x() - top_left.x()) * pixels_per_metre, (top_left.y() - xy.y()) * pixels_per_metre};
  }
  /// World xy of a pixel's centre.
  Eigen::Vector2d pixel_centre(int col, int row) const {
    return {top_left.x() + (col + 0.5) / pixels_per_metre, top_left.y() - (row + 0.5) / pixels_per_metre};
  }
  /// The closed square a pixel covers in world xy: (lo, hi) [m].
  std::pair<Eigen::Vector2d, Eigen::Vector2d> pixel_cell(int col, int row) const {
    return {{top_left.x() + col / pixels_per_metre, top_left.y() - (row + 1) / pixels_per_metre},
            {top_left.x() + (col + 1) / pixels_per_metre, top_left.y() - row / pixels_per_metre}};
  }
};

/// Whether the part of triangle (a, b, c) with z in [z_lo, z_hi] projects
/// onto the closed xy box [lo, hi] (a separating-axis test on the triangle
/// clipped to the slab; what the map draws mesh pixels by).
bool triangle_slab_meets_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                             double z_lo, double z_hi, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

/// Draws the map; `path` (world points, z ignored) is overlaid if non-empty.
TopDownMap top_down_map(const Forest& forest, const TopDownMapOptions& options = {},
                        const std::vector<Eigen::Vector3d>& path = {});

/// Overlays a polyline of world points (z ignored), `width_px` wide.
void draw_path(TopDownMap& map, const std::vector<Eigen::Vector3d>& path, Rgb colour = MapColours::kPath,
               double width_px = 2.0);
/// Fills a disc of `radius_px` pixels centred on world xy.
void draw_disc(TopDownMap& map, const Eigen::Vector2d& xy, double radius_px, Rgb colour);

/// Writes the map as an RGB PNG (scenes/png_io.hpp; std::runtime_error naming the path).
void write_map_png(const TopDownMap& map, const std::string& path);

}  // namespace rappids
