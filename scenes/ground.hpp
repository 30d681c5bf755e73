#pragma once
// The ground of a scene: a flat plane or a rough height field. It is both
// geometry (rendered, and measured by ground truth) and the reference the
// mission measures altitudes from (start height, flight envelope).
#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace rappids {

/// The ground: flat at z = `z0`, or a rough height field sampled on a regular
/// grid and interpolated linearly on two triangles per cell (the cell
/// [i, i+1] x [j, j+1] is split along its diagonal from (i, j) to
/// (i+1, j+1)), so that the rendered triangles and the analytic surface are
/// the same surface. Outside the grid the height is clamped to the edge.
struct Ground {
  bool rough = false;
  double z0 = 0.0;                               ///< flat height [m]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< grid corner (x, y) [m]
  double cell = 1.0;                             ///< grid spacing [m]
  int nx = 0;                                    ///< vertices along x
  int ny = 0;                                    ///< vertices along y
  std::vector<double> heights;                   ///< nx*ny, index i + nx*j [m]

  double vertex_height(int i, int j) const { return heights[static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * j]; }

  /// Height of the ground surface below (x, y) [m].
  double height(double x, double y) const {
    if (!rough) return z0;
    double gx = (x - origin.x()) / cell, gy = (y - origin.y()) / cell;
    gx = std::fmin(std::fmax(gx, 0.0), nx - 1.0);
    gy = std::fmin(std::fmax(gy, 0.0), ny - 1.0);
    int i = static_cast<int>(std::floor(gx)), j = static_cast<int>(std::floor(gy));
    if (i > nx - 2) i = nx - 2;
    if (j > ny - 2) j = ny - 2;
    const double fx = gx - i, fy = gy - j;
    const double h00 = vertex_height(i, j), h11 = vertex_height(i + 1, j + 1);
    if (fx >= fy) {  // lower triangle (i,j) (i+1,j) (i+1,j+1)
      const double h10 = vertex_height(i + 1, j);
      return h00 + fx * (h10 - h00) + fy * (h11 - h10);
    }
    const double h01 = vertex_height(i, j + 1);  // upper (i,j) (i+1,j+1) (i,j+1)
    return h00 + fy * (h01 - h00) + fx * (h11 - h01);
  }
  /// Highest and lowest point of the ground [m].
  double max_height() const;
  double min_height() const;
};

}  // namespace rappids
