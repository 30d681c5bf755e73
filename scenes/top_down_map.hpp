#pragma once
// A top-down RGB map of a Forest (the paper's Fig. 8 style): ground, the
// area outline, clearings, bushes, branch and trunk footprints, start (blue)
// and goal (green), and flight paths drawn on top. Image x = world +x
// (left to right), image up = world +y.
//
// Footprints are drawn as the union of each frustum's cross-section discs
// projected on xy without foreshortening: exact for vertical trunks, larger
// than the true shadow by at most the end radius at a tilted frustum's ends
// (a few cm for branches). This is a picture, not ground truth.
#include <cstdint>
#include <string>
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
};

/// The image and its world <-> pixel mapping.
struct TopDownMap {
  RgbImage image;
  Eigen::Vector2d top_left = Eigen::Vector2d::Zero();  ///< world (x, y) of the image's top-left corner [m]
  double pixels_per_metre = 10.0;

  /// Continuous pixel coordinates (col, row) of a world xy.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& xy) const {
    return {(xy.x() - top_left.x()) * pixels_per_metre, (top_left.y() - xy.y()) * pixels_per_metre};
  }
  /// World xy of a pixel's centre.
  Eigen::Vector2d pixel_centre(int col, int row) const {
    return {top_left.x() + (col + 0.5) / pixels_per_metre, top_left.y() - (row + 0.5) / pixels_per_metre};
  }
};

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
