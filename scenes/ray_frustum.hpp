#pragma once
// Exact analytic ray casting against a frustum Cone (shapes.hpp): the lateral
// surface (a quadric) and the two flat caps. This is the renderer's kernel
// for trunks and branches (Embree user geometry); it is free of Embree.
//
// A Cone is split along its axis into segments [s0, s1] (s = axial distance
// from Cone::a, 0 <= s0 < s1 <= L) only to give the BVH tighter boxes; every
// segment tests the lateral surface restricted to s in [s0, s1], plus a cap
// only if it owns that end of the cone, so the nearest hit over the segments
// of a cone is exactly the nearest hit on the cone.
//
// Rays of one frame share their origin o. Everything that depends only on the
// cone and o is computed once per frame (prepare_frustum_segment); the
// per-ray work is a short branch-free SIMD kernel (ray_frustum_kernel.inc,
// compiled once per instruction set by the Embree glue). The ray is
// p(t) = o + t d with any |d| > 0; t is returned in units of |d|.
//
// Numerics: double precision throughout (float only at the interface with
// Embree's rays), the discriminant as
//   B^2 - A C = R0^2 |d_perp|^2 - 2 R0 k (d.w)(q_perp.d) + k^2 (d.w)^2 |q_perp|^2 - (n.d)^2
// (n = w x (o - a)), which is free of the large cancelling terms of B^2 - A C
// for cylinders, and the two roots as h / A and C / h with
// h = -(B + sign(B) sqrt(disc)), C from double per-frame data. A float
// version lost up to 2 mm on strongly tapered cones seen along their axis
// from afar (B^2 - A C then cancels terms ~1e5 times larger than itself), so
// the kernel is double.
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "scenes/shapes.hpp"

namespace rappids {

/// One BVH primitive: a cone segment, with the per-frame data for one ray
/// origin (192 bytes, cache-line aligned).
struct alignas(64) FrustumSegment {
  // Per frame: depend on the ray origin o (set by prepare_frustum_segment).
  double qs;              ///< (o - a).w: axial coordinate of o [m]
  double qpx, qpy, qpz;   ///< q_perp = (o - a) - qs w [m]
  double nx, ny, nz;      ///< n = w x (o - a) [m]
  double r0;              ///< R0 = ra + k qs: radius of the infinite cone at qs [m]
  double c;               ///< C = |q_perp|^2 - R0^2 [m^2]
  double q2;              ///< |q_perp|^2 [m^2]
  double cap0_ds;         ///< s_cap0 - qs = -qs [m]
  double cap1_ds;         ///< s_cap1 - qs = L - qs [m]
  // Per segment, independent of o.
  double wx, wy, wz;      ///< unit axis
  double k;               ///< taper slope (rb - ra) / L
  double s0, s1;          ///< axial extent of the segment [m]
  double ra2, rb2;        ///< squared cap radii [m^2]
  std::uint32_t cone;    ///< index of the Cone in Forest::cones
  std::uint32_t caps;    ///< bit 0: cap at s = 0 must be tested, bit 1: cap at s = L
  std::uint32_t cap_eligible;  ///< per frame: bit 0 / 1: that cap of the cone can be hit from the origin
  bool owns_cap0;        ///< this segment starts at s = 0
  bool owns_cap1;        ///< this segment ends at s = L
};

/// Axis-aligned box [lo, hi] in W [m].
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

/// Fills the per-segment fields of `seg` for the part s in [s0, s1] of `cone`
/// (0 <= s0 < s1 <= |b - a|). The per-frame fields are left for
/// prepare_frustum_segment.
void init_frustum_segment(const Cone& cone, std::uint32_t cone_index, double s0, double s1,
                          FrustumSegment& seg);

/// Sets the per-frame fields of `seg` (whose per-segment fields are set) for
/// rays from `origin_W`, including which caps can be hit at all: a cap only
/// when the origin is on its outer side or inside the cone.
void prepare_frustum_segment(const Cone& cone, const Eigen::Vector3d& origin_W, FrustumSegment& seg);

/// Sets the per-frame fields of `seg` from `prepared`, a segment of the same
/// cone already prepared for this frame (cheaper than preparing again).
void copy_frustum_frame(const FrustumSegment& prepared, FrustumSegment& seg);

/// Tight box of the segment s in [s0, s1] of `cone`: the union of the boxes
/// of its two end discs (a frustum is the convex hull of its end discs).
Aabb frustum_segment_bounds(const Cone& cone, double s0, double s1);

}  // namespace rappids
