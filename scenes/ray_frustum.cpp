#include "scenes/ray_frustum.hpp"

#include <algorithm>

#include <Eigen/Geometry>

namespace rappids {

void init_frustum_segment(const Cone& cone, std::uint32_t cone_index, double s0, double s1,
                          FrustumSegment& seg) {
  const Eigen::Vector3d axis = cone.b - cone.a;
  const double len = axis.norm();
  const Eigen::Vector3d w = axis / len;
  seg = FrustumSegment{};
  seg.wx = w.x();
  seg.wy = w.y();
  seg.wz = w.z();
  seg.k = (cone.rb - cone.ra) / len;
  seg.s0 = s0;
  seg.s1 = s1;
  seg.ra2 = cone.ra * cone.ra;
  seg.rb2 = cone.rb * cone.rb;
  seg.cone = cone_index;
  seg.owns_cap0 = s0 <= 0.0;
  seg.owns_cap1 = s1 >= len;
  if (seg.owns_cap0) seg.s0 = 0.0;
  if (seg.owns_cap1) seg.s1 = len;
}

void prepare_frustum_segment(const Cone& cone, const Eigen::Vector3d& origin_W, FrustumSegment& seg) {
  const Eigen::Vector3d axis = cone.b - cone.a;
  const double len = axis.norm();
  const Eigen::Vector3d w = axis / len;
  const double k = (cone.rb - cone.ra) / len;
  const Eigen::Vector3d q = origin_W - cone.a;
  const double qs = q.dot(w);
  const Eigen::Vector3d qp = q - qs * w;
  const Eigen::Vector3d n = w.cross(q);
  const double r0 = cone.ra + k * qs;
  const double q2 = qp.squaredNorm();
  seg.qs = qs;
  seg.qpx = qp.x();
  seg.qpy = qp.y();
  seg.qpz = qp.z();
  seg.nx = n.x();
  seg.ny = n.y();
  seg.nz = n.z();
  seg.r0 = r0;
  seg.q2 = q2;
  seg.c = (std::sqrt(q2) - r0) * (std::sqrt(q2) + r0);
  seg.cap0_ds = -qs;
  seg.cap1_ds = len - qs;
  // A cap disc can be the first surface a ray meets only if the origin is on
  // the outer side of its plane; from inside the cone, a ray leaves through
  // a cap or the lateral surface, so then both caps are tested.
  const bool inside = qs >= 0.0 && qs <= len && std::sqrt(q2) <= r0;
  seg.cap_eligible = ((qs < 0.0 || inside) ? 1u : 0u) | ((qs > len || inside) ? 2u : 0u);
  seg.caps = seg.cap_eligible & ((seg.owns_cap0 ? 1u : 0u) | (seg.owns_cap1 ? 2u : 0u));
}

void copy_frustum_frame(const FrustumSegment& prepared, FrustumSegment& seg) {
  seg.qs = prepared.qs;
  seg.qpx = prepared.qpx;
  seg.qpy = prepared.qpy;
  seg.qpz = prepared.qpz;
  seg.nx = prepared.nx;
  seg.ny = prepared.ny;
  seg.nz = prepared.nz;
  seg.r0 = prepared.r0;
  seg.c = prepared.c;
  seg.q2 = prepared.q2;
  seg.cap0_ds = prepared.cap0_ds;
  seg.cap1_ds = prepared.cap1_ds;
  seg.cap_eligible = prepared.cap_eligible;
  seg.caps = seg.cap_eligible & ((seg.owns_cap0 ? 1u : 0u) | (seg.owns_cap1 ? 2u : 0u));
}

Aabb frustum_segment_bounds(const Cone& cone, double s0, double s1) {
  const Eigen::Vector3d axis = cone.b - cone.a;
  const double len = axis.norm();
  const Eigen::Vector3d w = axis / len;
  // A disc of radius r and unit normal w spans r * sqrt(1 - w_i^2) along axis i.
  const Eigen::Vector3d extent_per_radius =
      (Eigen::Vector3d::Ones() - w.cwiseProduct(w)).cwiseMax(0.0).cwiseSqrt();
  Aabb box;
  box.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  box.hi = -box.lo;
  for (const double s : {s0, s1}) {
    const double r = cone.ra + (cone.rb - cone.ra) * (s / len);
    const Eigen::Vector3d centre = cone.a + s * w;
    box.lo = box.lo.cwiseMin(centre - r * extent_per_radius);
    box.hi = box.hi.cwiseMax(centre + r * extent_per_radius);
  }
  return box;
}

}  // namespace rappids
