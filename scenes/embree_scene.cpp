// EmbreeScene: validation of the geometry, the BVH build (cone segments as
// user geometry, point spheres, a rough ground's triangles and skirts).
#include "scenes/embree_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/check.hpp"
#include "scenes/embree_internal.hpp"
#include "scenes/ground_extent.hpp"
#include "scenes/mesh_check.hpp"
#include "scenes/ray_frustum.hpp"

namespace rappids {

void EmbreeSceneOptions::validate() const {
  check::require(!std::isnan(max_segment_length), "EmbreeSceneOptions.max_segment_length",
                 "must be a number (<= 0 disables splitting)", max_segment_length);
  check::one_of("EmbreeSceneOptions.kernel_isa", kernel_isa, {"auto", "sse2", "avx2", "avx512"});
}

namespace {

float round_down(double v) {
  const float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float round_up(double v) {
  const float f = static_cast<float>(v);
  return static_cast<double>(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

void cone_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* impl = static_cast<const EmbreeScene::Impl*>(args->geometryUserPtr);
  const FrustumSegment& seg = impl->segments[args->primID];
  const Aabb box = frustum_segment_bounds(impl->cones[seg.cone], seg.s0, seg.s1);
  // Round outward, and pad by a few float ulps at scene scale: Embree tests
  // boxes with the float ray, the kernel hits with the double origin.
  const double pad = 1e-6 * (1.0 + box.hi.cwiseAbs().maxCoeff() + box.lo.cwiseAbs().maxCoeff());
  RTCBounds* b = args->bounds_o;
  b->lower_x = round_down(box.lo.x() - pad);
  b->lower_y = round_down(box.lo.y() - pad);
  b->lower_z = round_down(box.lo.z() - pad);
  b->upper_x = round_up(box.hi.x() + pad);
  b->upper_y = round_up(box.hi.y() + pad);
  b->upper_z = round_up(box.hi.z() + pad);
}

// Every coordinate finite: "<field>[k] must be finite, got nan".
void check_finite_point(const std::string& field, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) check::finite(check::indexed(field, static_cast<std::size_t>(k)), v[k]);
}

void validate_geometry(const SceneGeometry& geometry) {
  for (std::size_t i = 0; i < geometry.cones.size(); ++i) {
    const Cone& c = geometry.cones[i];
    const std::string name = check::indexed("SceneGeometry.cones", i);
    check_finite_point(name + ".a", c.a);
    check_finite_point(name + ".b", c.b);
    check::require((c.b - c.a).norm() > 0.0, name, "must have a length > 0 (|b - a|)", (c.b - c.a).norm());
    check::positive(name + ".ra", c.ra);
    check::positive(name + ".rb", c.rb);
  }
  for (std::size_t i = 0; i < geometry.spheres.size(); ++i) {
    const Sphere& s = geometry.spheres[i];
    const std::string name = check::indexed("SceneGeometry.spheres", i);
    check_finite_point(name + ".center", s.center);
    check::positive(name + ".radius", s.radius);
  }
  const Ground& g = geometry.ground;
  check::finite("SceneGeometry.ground.z0", g.z0);
  if (g.rough) {
    check::at_least("SceneGeometry.ground.nx", g.nx, 2);
    check::at_least("SceneGeometry.ground.ny", g.ny, 2);
    check::positive("SceneGeometry.ground.cell", g.cell);
    const std::size_t cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
    check::require(g.heights.size() == cells, "SceneGeometry.ground.heights",
                   "must hold nx*ny = " + check::number(cells) + " values", g.heights.size());
    for (std::size_t i = 0; i < g.heights.size(); ++i)
      check::finite(check::indexed("SceneGeometry.ground.heights", i), g.heights[i]);
    check::finite("SceneGeometry.ground.origin.x", g.origin.x());
    check::finite("SceneGeometry.ground.origin.y", g.origin.y());
  }
  if (!geometry.mesh.empty() || !geometry.mesh.vertices.empty()) {
    TriangleMesh rounded = geometry.mesh;  // as rendered: float vertices
    for (Eigen::Vector3d& v : rounded.vertices) v = v.cast<float>().cast<double>();
    check_mesh(rounded, "SceneGeometry.mesh");
  }
}

void add_mesh(RTCDevice device, RTCScene scene, const TriangleMesh& mesh, RTCBuildQuality quality, unsigned& geom_id) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangles.size()));
  if (vertices == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geom);
    return;  // the error callback has recorded why
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) indices[3 * t + k] = mesh.triangles[t][k];
  rtcSetGeometryBuildQuality(geom, quality);
  rtcCommitGeometry(geom);
  geom_id = rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
}

/// Distance [m] by which the rough ground's skirts continue the clamped edge
/// heights outward (beyond any camera range; obj_export writes the same).
constexpr double kSkirtLength = kGroundSkirtLength;

void add_rough_ground(RTCDevice device, RTCScene scene, const Ground& g, bool high_quality, unsigned& geom_id) {
  // Vertex grid (nx + 2) x (ny + 2): the height field's vertices plus one ring
  // kSkirtLength outside carrying the clamped edge heights. Every cell is
  // split along the diagonal (i, j)-(i+1, j+1) as Ground::height does; the
  // skirt cells are planar (constant along the outward direction), so they
  // are exactly the clamped surface.
  const int ex = g.nx + 2, ey = g.ny + 2;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), static_cast<std::size_t>(ex) * ey));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned),
                                                                 static_cast<std::size_t>(ex - 1) * (ey - 1) * 2));
  if (vertices == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geom);
    return;  // the error callback has recorded why
  }
  const double x_last = g.origin.x() + (g.nx - 1) * g.cell, y_last = g.origin.y() + (g.ny - 1) * g.cell;
  auto coord = [](int e, int n, double origin, double last, double cell) {
    if (e == 0) return origin - kSkirtLength;
    if (e == n + 1) return last + kSkirtLength;
    return origin + (e - 1) * cell;
  };
  for (int j = 0; j < ey; ++j) {
    for (int i = 0; i < ex; ++i) {
      const int gi = std::clamp(i - 1, 0, g.nx - 1), gj = std::clamp(j - 1, 0, g.ny - 1);
      float* v = vertices + 3 * (static_cast<std::size_t>(j) * ex + i);
      v[0] = static_cast<float>(coord(i, g.nx, g.origin.x(), x_last, g.cell));
      v[1] = static_cast<float>(coord(j, g.ny, g.origin.y(), y_last, g.cell));
      v[2] = static_cast<float>(g.vertex_height(gi, gj));
    }
  }
  std::size_t t = 0;
  for (int j = 0; j + 1 < ey; ++j) {
    for (int i = 0; i + 1 < ex; ++i) {
      const unsigned v00 = static_cast<unsigned>(j * ex + i), v10 = v00 + 1;
      const unsigned v01 = v00 + static_cast<unsigned>(ex), v11 = v01 + 1;
      unsigned* tri = indices + 6 * t++;
      tri[0] = v00; tri[1] = v10; tri[2] = v11;  // lower: (i,j) (i+1,j) (i+1,j+1)
      tri[3] = v00; tri[4] = v11; tri[5] = v01;  // upper: (i,j) (i+1,j+1) (i,j+1)
    }
  }
  rtcSetGeometryBuildQuality(geom, high_quality ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM);
  rtcCommitGeometry(geom);
  geom_id = rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
}

}  // namespace

EmbreeScene::EmbreeScene(const SceneGeometry& geometry, const EmbreeDevice& device, const EmbreeSceneOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  validate_geometry(geometry);
  Impl& m = *impl_;
  m.kernels = embree_internal::select_cone_kernels(options.kernel_isa);
  m.device = device.state_;
  RTCDevice dev = m.device->device;
  m.cones = geometry.cones;
  m.sphere_count = geometry.spheres.size();
  m.rough = geometry.ground.rough;
  m.ground_z0 = geometry.ground.z0;
  m.ground_min = m.rough ? round_down(geometry.ground.min_height()) - 1e-3 : m.ground_z0;

  for (std::uint32_t i = 0; i < m.cones.size(); ++i) {
    const Cone& c = m.cones[i];
    const double len = (c.b - c.a).norm();
    const int pieces =
        options.max_segment_length > 0.0 ? std::max(1, static_cast<int>(std::ceil(len / options.max_segment_length))) : 1;
    for (int p = 0; p < pieces; ++p) {
      const double s0 = len * p / pieces, s1 = (p + 1 == pieces) ? len : len * (p + 1) / pieces;
      FrustumSegment seg;
      init_frustum_segment(c, i, s0, s1, seg);
      m.segments.push_back(seg);
    }
  }

  m.scene = rtcNewScene(dev);
  m.device->throw_if_error("rtcNewScene");
  const RTCBuildQuality quality = options.high_quality_bvh ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM;
  rtcSetSceneBuildQuality(m.scene, quality);
  m.mesh_triangle_count = geometry.mesh.triangles.size();
  // Watertight triangles (rough ground, meshes; costs ~5 %).
  if (m.rough || m.mesh_triangle_count > 0) rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);

  if (!m.segments.empty()) {
    RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(m.segments.size()));
    rtcSetGeometryUserData(geom, &m);
    rtcSetGeometryBoundsFunction(geom, cone_bounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, embree_internal::cone_intersect);
    rtcSetGeometryOccludedFunction(geom, embree_internal::cone_occluded);
    rtcSetGeometryBuildQuality(geom, quality);
    rtcCommitGeometry(geom);
    m.cone_geom = rtcAttachGeometry(m.scene, geom);
    rtcReleaseGeometry(geom);
    m.device->throw_if_error("EmbreeScene: cone geometry");
  }
  if (!geometry.spheres.empty()) {
    RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                          4 * sizeof(float), geometry.spheres.size()));
    if (v != nullptr) {
      for (std::size_t i = 0; i < geometry.spheres.size(); ++i) {
        const Sphere& s = geometry.spheres[i];
        v[4 * i + 0] = static_cast<float>(s.center.x());
        v[4 * i + 1] = static_cast<float>(s.center.y());
        v[4 * i + 2] = static_cast<float>(s.center.z());
        v[4 * i + 3] = static_cast<float>(s.radius);
      }
      rtcSetGeometryBuildQuality(geom, quality);
      rtcCommitGeometry(geom);
      m.sphere_geom = rtcAttachGeometry(m.scene, geom);
    }
    rtcReleaseGeometry(geom);
    m.device->throw_if_error("EmbreeScene: sphere geometry");
  }
  if (m.rough) {
    add_rough_ground(dev, m.scene, geometry.ground, options.high_quality_bvh, m.ground_geom);
    m.device->throw_if_error("EmbreeScene: ground geometry");
  }
  if (m.mesh_triangle_count > 0) {
    add_mesh(dev, m.scene, geometry.mesh, quality, m.mesh_geom);
    m.device->throw_if_error("EmbreeScene: mesh geometry");
  }
  rtcCommitScene(m.scene);
  m.device->throw_if_error("rtcCommitScene");
}

EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

std::size_t EmbreeScene::cone_count() const { return impl_->cones.size(); }
std::size_t EmbreeScene::sphere_count() const { return impl_->sphere_count; }
std::size_t EmbreeScene::mesh_triangle_count() const { return impl_->mesh_triangle_count; }
std::size_t EmbreeScene::cone_segment_count() const { return impl_->segments.size(); }
bool EmbreeScene::rough_ground() const { return impl_->rough; }
const char* EmbreeScene::kernel_isa() const { return impl_->kernels.isa; }

}  // namespace rappids
