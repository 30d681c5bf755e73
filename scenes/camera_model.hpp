#pragma once
// The depth camera's data model, shared by the renderer (scenes/) and the
// planner (planners/). Header-only and free of Embree: the planner links this
// and nothing else of scenes/.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenes/check.hpp"
#include "scenes/fields.hpp"

namespace rappids {

/// Pinhole intrinsics of a depth camera in the optical frame C
/// (x right, y down, z forward). Defaults: Intel D435i at 640x480.
struct PinholeIntrinsics {
  int width = 640;          ///< image width [px]
  int height = 480;         ///< image height [px]
  double fx = 386.0;        ///< focal length along x [px]
  double fy = 386.0;        ///< focal length along y [px]
  double cx = 320.0;        ///< principal point x [px]
  double cy = 240.0;        ///< principal point y [px]
  double min_range = 0.1;   ///< nearest z-depth the sensor reports [m]
  double max_range = 10.0;  ///< farthest z-depth the sensor reports [m]

  /// Largest image accepted (a guard against typos such as 16384 x 16384:
  /// every frame holds width*height depths, and episodes keep frames).
  static constexpr long long kMaxPixels = 4096LL * 4096LL;

  /// What each field must be: the one list validate(), the suite parser
  /// (`episode.camera`) and run.json (`camera`) use (scenes/fields.hpp).
  static constexpr auto field_table() {
    using K = PinholeIntrinsics;
    using namespace fields;
    return std::array{
        integer("width", &K::width, closed(1, 16384), "px"),
        integer("height", &K::height, closed(1, 16384), "px"),
        number("fx", &K::fx, positive(), "px"),
        number("fy", &K::fy, positive(), "px"),
        number("cx", &K::cx, finite(), "px"),
        number("cy", &K::cy, finite(), "px"),
        number("min_range", &K::min_range, positive(), "m"),
        number("max_range", &K::max_range, positive(), "m"),
    };
  }

  /// Throws std::invalid_argument naming the first bad field: the table's
  /// requirements, then width x height <= kMaxPixels, max_range > min_range.
  void validate() const {
    fields::validate(*this, "PinholeIntrinsics");
    if (static_cast<long long>(width) * height > kMaxPixels)
      throw std::invalid_argument("PinholeIntrinsics width x height is invalid: " + std::to_string(width) + " x " +
                                  std::to_string(height) + " = " +
                                  std::to_string(static_cast<long long>(width) * height) +
                                  " pixels, more than the limit " + std::to_string(kMaxPixels) + " (4096 x 4096)");
    check::greater("PinholeIntrinsics.max_range", max_range, min_range, "min_range");
  }

  /// The same camera (same field of view) at another resolution: fx, cx
  /// scale with the width, fy, cy with the height.
  PinholeIntrinsics resized(int new_width, int new_height) const {
    PinholeIntrinsics k = *this;
    const double sx = static_cast<double>(new_width) / width, sy = static_cast<double>(new_height) / height;
    k.width = new_width;
    k.height = new_height;
    k.fx *= sx;
    k.cx *= sx;
    k.fy *= sy;
    k.cy *= sy;
    return k;
  }

  /// Point in C at z-depth `depth` seen through pixel coordinates (u, v)
  /// (continuous; pixel centres are at integer + 0.5).
  Eigen::Vector3d back_project(double u, double v, double depth) const {
    return {depth * (u - cx) / fx, depth * (v - cy) / fy, depth};
  }
  /// Continuous pixel coordinates of a point in C (z > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& p_C) const {
    return {fx * p_C.x() / p_C.z() + cx, fy * p_C.y() / p_C.z() + cy};
  }
};

/// A z-depth image: row-major uint16 millimetres, 0 meaning no return,
/// as RealSense cameras deliver them. Pixel (col, row) covers
/// [col, col+1) x [row, row+1) in continuous pixel coordinates.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> mm;  ///< width*height values, row-major

  DepthImage() = default;
  DepthImage(int w, int h) : width(w), height(h), mm(static_cast<std::size_t>(w) * h, 0) {}

  std::uint16_t at(int col, int row) const { return mm[static_cast<std::size_t>(row) * width + col]; }
  std::uint16_t& at(int col, int row) { return mm[static_cast<std::size_t>(row) * width + col]; }
  /// Depth in metres, 0 for no return.
  double depth_m(int col, int row) const { return at(col, row) * 1e-3; }
};

}  // namespace rappids
