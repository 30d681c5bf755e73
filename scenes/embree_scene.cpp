// The Embree glue: device, scene and ray caster. This is the one translation
// unit that includes Embree (device, scene and caster share Embree handles,
// and no header may carry an Embree type).
#include "scenes/embree_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define RAPPIDS_HAVE_MXCSR 1
#define RAPPIDS_HAVE_X86_CLONES 1  // SSE2 / AVX2 / AVX-512 copies of the cone kernel
#else
#define RAPPIDS_HAVE_X86_CLONES 0
#endif

#include "scenes/ray_frustum.hpp"

namespace rappids {

// ---------------------------------------------------------------------------
// Device

struct EmbreeDevice::State {
  RTCDevice device = nullptr;
  std::string config;
  std::mutex mutex;                 // guards `message`
  std::string message;              // first error recorded since the last check
  std::atomic<bool> has_error{false};

  ~State() {
    if (device != nullptr) rtcReleaseDevice(device);
  }

  void record(RTCError code, const char* text) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!has_error.load(std::memory_order_relaxed)) {
      message = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (text != nullptr ? text : "");
      has_error.store(true, std::memory_order_release);
    }
  }

  /// Throws the recorded error (if any), prefixed with what was being done.
  void throw_if_error(const char* what) {
    if (!has_error.load(std::memory_order_acquire)) return;
    std::string text;
    {
      std::lock_guard<std::mutex> lock(mutex);
      text = message;
      message.clear();
      has_error.store(false, std::memory_order_relaxed);
    }
    throw std::runtime_error(std::string(what) + ": " + text);
  }
};

namespace {

// Embree calls this on the thread where the error happened; it must not
// throw, so it only records.
void on_embree_error(void* user_ptr, RTCError code, const char* text) {
  static_cast<EmbreeDevice::State*>(user_ptr)->record(code, text);
}

const char* embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE: return "none";
    case RTC_ERROR_UNKNOWN: return "unknown";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "?";
}

}  // namespace

EmbreeDevice::EmbreeDevice(const std::string& config) : state_(std::make_shared<State>()) {
  state_->config = config;
  rtcGetDeviceError(nullptr);  // clear this thread's stale creation error, if any
  state_->device = rtcNewDevice(config.c_str());
  // Creation errors are reported through the thread-local "null device" error
  // (no callback can be installed yet). Should Embree return a device and
  // still report an error, that is a failure too. (Embree 3.13 silently
  // ignores unknown option names; malformed values are errors.)
  const RTCError creation_error = rtcGetDeviceError(nullptr);
  if (state_->device == nullptr || creation_error != RTC_ERROR_NONE) {
    throw std::runtime_error("EmbreeDevice: Embree rejected the configuration \"" + config +
                             "\" (error: " + embree_error_name(creation_error) + ")");
  }
  rtcSetDeviceErrorFunction(state_->device, on_embree_error, state_.get());
}

EmbreeDevice::~EmbreeDevice() = default;
EmbreeDevice::EmbreeDevice(EmbreeDevice&&) noexcept = default;
EmbreeDevice& EmbreeDevice::operator=(EmbreeDevice&&) noexcept = default;

const std::string& EmbreeDevice::config() const { return state_->config; }

long EmbreeDevice::embree_version() const {
  const long v = static_cast<long>(rtcGetDeviceProperty(state_->device, RTC_DEVICE_PROPERTY_VERSION));
  state_->throw_if_error("rtcGetDeviceProperty");
  return v;
}

long EmbreeDevice::property(int rtc_device_property) const {
  const long v = static_cast<long>(
      rtcGetDeviceProperty(state_->device, static_cast<RTCDeviceProperty>(rtc_device_property)));
  state_->throw_if_error(("rtcGetDeviceProperty(" + std::to_string(rtc_device_property) + ")").c_str());
  return v;
}

// ---------------------------------------------------------------------------
// Scene

void EmbreeSceneOptions::validate() const {
  if (std::isnan(max_segment_length))
    throw std::invalid_argument("EmbreeSceneOptions.max_segment_length is invalid: nan");
  if (kernel_isa != "auto" && kernel_isa != "sse2" && kernel_isa != "avx2" && kernel_isa != "avx512")
    throw std::invalid_argument("EmbreeSceneOptions.kernel_isa is invalid: \"" + kernel_isa +
                                "\" (valid: auto, sse2, avx2, avx512)");
}

namespace {
struct ConePacket;
using ConePacketFn = void (*)(const FrustumSegment&, const ConePacket&);
/// The cone kernels of one instruction set.
struct ConeKernels {
  const char* isa;
  ConePacketFn intersect;
  ConePacketFn occluded;
};
}  // namespace

struct EmbreeScene::Impl {
  ConeKernels kernels{};
  std::shared_ptr<EmbreeDevice::State> device;
  RTCScene scene = nullptr;
  std::vector<Cone> cones;
  std::vector<FrustumSegment> segments;  // per-segment fields only
  std::size_t sphere_count = 0;
  bool rough = false;
  double ground_z0 = 0.0;
  double ground_min = 0.0;  // lowest point of a rough ground, rounded down to float
  unsigned cone_geom = RTC_INVALID_GEOMETRY_ID;
  unsigned sphere_geom = RTC_INVALID_GEOMETRY_ID;
  unsigned ground_geom = RTC_INVALID_GEOMETRY_ID;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
  }
};

namespace {

/// What the caster hands to the user-geometry callbacks: Embree's context
/// first (Embree passes our pointer through), then the per-origin data.
struct CasterContext {
  RTCIntersectContext base;
  const FrustumSegment* segments;
  const ConeKernels* kernels;
};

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

// ---- The cone kernels, compiled once per instruction set ------------------

/// One Embree ray packet as plain SoA pointers (see ray_frustum_kernel.inc).
struct ConePacket {
  int n;
  const int* valid;
  const float *dx, *dy, *dz, *tnear;
  float* tfar;
  float *ngx, *ngy, *ngz, *u, *v;
  unsigned *prim_id, *geom_id, *inst_id;
  unsigned prim, geom, inst;
};

#if !defined(__SSE2__)
/// Portable lane-wise square root for targets without SSE2.
template <class V>
V sqrt_lanes(V v) {
  for (int j = 0; j < static_cast<int>(sizeof(V) / sizeof(double)); ++j) v[j] = std::sqrt(v[j]);
  return v;
}
#endif

namespace isa_sse2 {  // the baseline: every x86-64 CPU (and portable elsewhere)
#define RAPPIDS_KERNEL_WIDTH 2
#if defined(__SSE2__)
#define RAPPIDS_KERNEL_SQRT(x) ((VD)_mm_sqrt_pd((__m128d)(x)))
#else
#define RAPPIDS_KERNEL_SQRT(x) sqrt_lanes(x)
#endif
#include "scenes/ray_frustum_kernel.inc"
#undef RAPPIDS_KERNEL_SQRT
#undef RAPPIDS_KERNEL_WIDTH
}  // namespace isa_sse2

#if RAPPIDS_HAVE_X86_CLONES
#pragma GCC push_options
#pragma GCC target("avx2")
namespace isa_avx2 {
#define RAPPIDS_KERNEL_WIDTH 4
#define RAPPIDS_KERNEL_SQRT(x) ((VD)_mm256_sqrt_pd((__m256d)(x)))
#include "scenes/ray_frustum_kernel.inc"
#undef RAPPIDS_KERNEL_SQRT
#undef RAPPIDS_KERNEL_WIDTH
}  // namespace isa_avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl")
namespace isa_avx512 {
#define RAPPIDS_KERNEL_WIDTH 8
// (maskz form: _mm512_sqrt_pd trips a false -Wmaybe-uninitialized in GCC 12)
#define RAPPIDS_KERNEL_SQRT(x) ((VD)_mm512_maskz_sqrt_pd(static_cast<__mmask8>(0xFF), (__m512d)(x)))
#include "scenes/ray_frustum_kernel.inc"
#undef RAPPIDS_KERNEL_SQRT
#undef RAPPIDS_KERNEL_WIDTH
}  // namespace isa_avx512
#pragma GCC pop_options
#endif

bool isa_supported(const std::string& isa) {
  if (isa == "sse2") return true;
#if RAPPIDS_HAVE_X86_CLONES
  __builtin_cpu_init();
  if (isa == "avx2") return __builtin_cpu_supports("avx2");
  if (isa == "avx512")
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl");
#endif
  return false;
}

ConeKernels cone_kernels(const std::string& isa) {
#if RAPPIDS_HAVE_X86_CLONES
  if (isa == "avx512") return {"avx512", isa_avx512::cone_packet<false>, isa_avx512::cone_packet<true>};
  if (isa == "avx2") return {"avx2", isa_avx2::cone_packet<false>, isa_avx2::cone_packet<true>};
#endif
  (void)isa;
  return {"sse2", isa_sse2::cone_packet<false>, isa_sse2::cone_packet<true>};
}

std::string resolve_isa(const std::string& requested) {
  if (requested == "auto") {
    for (const char* isa : {"avx512", "avx2", "sse2"})
      if (isa_supported(isa)) return isa;
  }
  if (requested != "sse2" && requested != "avx2" && requested != "avx512")
    throw std::invalid_argument("EmbreeSceneOptions.kernel_isa is invalid: \"" + requested +
                                "\" (valid: auto, sse2, avx2, avx512)");
  if (!isa_supported(requested))
    throw std::invalid_argument("EmbreeSceneOptions.kernel_isa is invalid: \"" + requested +
                                "\" is not supported by this CPU");
  return requested;
}

// Embree's callbacks: unpack the packet, pad it to a multiple of 8 lanes if
// needed (Embree's packets have 1, 4, 8 or 16 lanes), run the kernel.
template <bool kOccluded>
void run_cone_kernel(ConePacketFn fn, const FrustumSegment& seg, const int* valid, RTCRayN* ray, RTCHitN* hit,
                     unsigned n, unsigned prim, unsigned geom, unsigned inst) {
  if (n % 8 == 0) {
    ConePacket p{static_cast<int>(n), valid, &RTCRayN_dir_x(ray, n, 0), &RTCRayN_dir_y(ray, n, 0),
                 &RTCRayN_dir_z(ray, n, 0), &RTCRayN_tnear(ray, n, 0), &RTCRayN_tfar(ray, n, 0),
                 nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, prim, geom, inst};
    if (!kOccluded) {
      p.ngx = &RTCHitN_Ng_x(hit, n, 0);
      p.ngy = &RTCHitN_Ng_y(hit, n, 0);
      p.ngz = &RTCHitN_Ng_z(hit, n, 0);
      p.u = &RTCHitN_u(hit, n, 0);
      p.v = &RTCHitN_v(hit, n, 0);
      p.prim_id = &RTCHitN_primID(hit, n, 0);
      p.geom_id = &RTCHitN_geomID(hit, n, 0);
      p.inst_id = &RTCHitN_instID(hit, n, 0, 0);
    }
    fn(seg, p);
    return;
  }
  // Small packets (1 or 4 lanes): copy into 8 padded lanes and back.
  for (unsigned first = 0; first < n; first += 8) {
    const unsigned m = std::min(8u, n - first);
    alignas(64) int pv[8] = {};
    alignas(64) float dx[8] = {}, dy[8] = {}, dz[8] = {}, tn[8] = {}, tf[8] = {};
    alignas(64) float ngx[8] = {}, ngy[8] = {}, ngz[8] = {}, u[8] = {}, v[8] = {};
    alignas(64) unsigned pid[8] = {}, gid[8] = {}, iid[8] = {};
    for (unsigned j = 0; j < m; ++j) {
      const unsigned k = first + j;
      pv[j] = valid[k];
      dx[j] = RTCRayN_dir_x(ray, n, k);
      dy[j] = RTCRayN_dir_y(ray, n, k);
      dz[j] = RTCRayN_dir_z(ray, n, k);
      tn[j] = RTCRayN_tnear(ray, n, k);
      tf[j] = RTCRayN_tfar(ray, n, k);
    }
    ConePacket p{8, pv, dx, dy, dz, tn, tf, ngx, ngy, ngz, u, v, pid, gid, iid, prim, geom, inst};
    fn(seg, p);
    for (unsigned j = 0; j < m; ++j) {
      const unsigned k = first + j;
      const bool changed = tf[j] != RTCRayN_tfar(ray, n, k);
      RTCRayN_tfar(ray, n, k) = tf[j];
      if (!kOccluded && changed) {
        RTCHitN_Ng_x(hit, n, k) = ngx[j];
        RTCHitN_Ng_y(hit, n, k) = ngy[j];
        RTCHitN_Ng_z(hit, n, k) = ngz[j];
        RTCHitN_u(hit, n, k) = u[j];
        RTCHitN_v(hit, n, k) = v[j];
        RTCHitN_primID(hit, n, k) = pid[j];
        RTCHitN_geomID(hit, n, k) = gid[j];
        RTCHitN_instID(hit, n, k, 0) = iid[j];
      }
    }
  }
}

void cone_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const CasterContext*>(args->context);
  const unsigned n = args->N;
  run_cone_kernel<false>(ctx->kernels->intersect, ctx->segments[args->primID], args->valid,
                         RTCRayHitN_RayN(args->rayhit, n), RTCRayHitN_HitN(args->rayhit, n), n, args->primID,
                         args->geomID, args->context->instID[0]);
}

void cone_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const CasterContext*>(args->context);
  run_cone_kernel<true>(ctx->kernels->occluded, ctx->segments[args->primID], args->valid, args->ray, nullptr,
                        args->N, args->primID, args->geomID, args->context->instID[0]);
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void validate_geometry(const SceneGeometry& geometry) {
  for (std::size_t i = 0; i < geometry.cones.size(); ++i) {
    const Cone& c = geometry.cones[i];
    const std::string name = "SceneGeometry.cones[" + std::to_string(i) + "]";
    if (!finite(c.a) || !finite(c.b)) throw std::invalid_argument(name + " has a non-finite end point");
    if (!((c.b - c.a).norm() > 0.0)) throw std::invalid_argument(name + " has zero length");
    if (!(c.ra > 0.0) || !std::isfinite(c.ra)) throw std::invalid_argument(name + ".ra is invalid: " + std::to_string(c.ra));
    if (!(c.rb > 0.0) || !std::isfinite(c.rb)) throw std::invalid_argument(name + ".rb is invalid: " + std::to_string(c.rb));
  }
  for (std::size_t i = 0; i < geometry.spheres.size(); ++i) {
    const Sphere& s = geometry.spheres[i];
    const std::string name = "SceneGeometry.spheres[" + std::to_string(i) + "]";
    if (!finite(s.center)) throw std::invalid_argument(name + ".center is not finite");
    if (!(s.radius > 0.0) || !std::isfinite(s.radius))
      throw std::invalid_argument(name + ".radius is invalid: " + std::to_string(s.radius));
  }
  const Ground& g = geometry.ground;
  if (!std::isfinite(g.z0)) throw std::invalid_argument("SceneGeometry.ground.z0 is not finite");
  if (g.rough) {
    if (g.nx < 2) throw std::invalid_argument("SceneGeometry.ground.nx is invalid: " + std::to_string(g.nx));
    if (g.ny < 2) throw std::invalid_argument("SceneGeometry.ground.ny is invalid: " + std::to_string(g.ny));
    if (!(g.cell > 0.0) || !std::isfinite(g.cell))
      throw std::invalid_argument("SceneGeometry.ground.cell is invalid: " + std::to_string(g.cell));
    if (g.heights.size() != static_cast<std::size_t>(g.nx) * g.ny)
      throw std::invalid_argument("SceneGeometry.ground.heights has " + std::to_string(g.heights.size()) +
                                  " values, expected nx*ny = " + std::to_string(static_cast<std::size_t>(g.nx) * g.ny));
    for (double h : g.heights)
      if (!std::isfinite(h)) throw std::invalid_argument("SceneGeometry.ground.heights has a non-finite value");
    if (!g.origin.allFinite()) throw std::invalid_argument("SceneGeometry.ground.origin is not finite");
  }
}

/// Distance [m] by which the rough ground's skirts continue the clamped edge
/// heights outward (beyond any camera range).
constexpr double kSkirtLength = 1000.0;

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
  m.kernels = cone_kernels(resolve_isa(options.kernel_isa));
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
  if (m.rough) rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);  // watertight triangle ground (costs ~5 %)

  if (!m.segments.empty()) {
    RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(m.segments.size()));
    rtcSetGeometryUserData(geom, &m);
    rtcSetGeometryBoundsFunction(geom, cone_bounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, cone_intersect);
    rtcSetGeometryOccludedFunction(geom, cone_occluded);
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
  rtcCommitScene(m.scene);
  m.device->throw_if_error("rtcCommitScene");
}

EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

std::size_t EmbreeScene::cone_count() const { return impl_->cones.size(); }
std::size_t EmbreeScene::sphere_count() const { return impl_->sphere_count; }
std::size_t EmbreeScene::cone_segment_count() const { return impl_->segments.size(); }
bool EmbreeScene::rough_ground() const { return impl_->rough; }
const char* EmbreeScene::kernel_isa() const { return impl_->kernels.isa; }

// ---------------------------------------------------------------------------
// Ray caster

struct RayCaster::Impl {
  const EmbreeScene::Impl* scene = nullptr;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  float ox = 0, oy = 0, oz = 0;
  float ground_dz = 0;  // z0 - origin.z (flat ground only)
  std::vector<FrustumSegment> segments;
};

RayCaster::RayCaster() : impl_(std::make_unique<Impl>()) {}
RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

void RayCaster::reset(const EmbreeScene& scene, const Eigen::Vector3d& origin_W) {
  if (!origin_W.allFinite()) throw std::invalid_argument("RayCaster::reset: origin is not finite");
  Impl& c = *impl_;
  const EmbreeScene::Impl& s = *scene.impl_;
  c.scene = &s;
  c.origin = origin_W;
  c.ox = static_cast<float>(origin_W.x());
  c.oy = static_cast<float>(origin_W.y());
  c.oz = static_cast<float>(origin_W.z());
  c.ground_dz = static_cast<float>((s.rough ? s.ground_min : s.ground_z0) - origin_W.z());
  c.segments.resize(s.segments.size());  // no reallocation once large enough
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    c.segments[i] = s.segments[i];
    // The segments of a cone are consecutive: prepare the cone once.
    if (i > 0 && c.segments[i].cone == c.segments[i - 1].cone)
      copy_frustum_frame(c.segments[i - 1], c.segments[i]);
    else
      prepare_frustum_segment(s.cones[c.segments[i].cone], origin_W, c.segments[i]);
  }
}

const Eigen::Vector3d& RayCaster::origin() const { return impl_->origin; }

void RayCaster::intersect16(const RayPacket16& rays, RayHits16& hits, HitDetail detail) const {
  const Impl& c = *impl_;
  if (c.scene == nullptr) throw std::logic_error("RayCaster::intersect16 called before reset()");
  const EmbreeScene::Impl& s = *c.scene;
  const float inf = std::numeric_limits<float>::infinity();

  // Simple fixed-length loops without branches: the compiler vectorises them.
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  alignas(64) float t_ground[16];
  for (int i = 0; i < 16; ++i) valid[i] = rays.active[i] != 0 ? -1 : 0;
  for (int i = 0; i < 16; ++i) {
    rh.ray.org_x[i] = c.ox;
    rh.ray.org_y[i] = c.oy;
    rh.ray.org_z[i] = c.oz;
    rh.ray.tnear[i] = 0.0f;
    rh.ray.dir_x[i] = rays.dx[i];
    rh.ray.dir_y[i] = rays.dy[i];
    rh.ray.dir_z[i] = rays.dz[i];
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = static_cast<unsigned>(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  if (!s.rough) {
    // Flat ground: intersected here, never in the BVH; the ray is cut at it.
    for (int i = 0; i < 16; ++i) {
      const float tg = c.ground_dz / rays.dz[i];
      const bool ground = (tg >= 0.0f) & (tg < rays.tmax[i]);
      t_ground[i] = ground ? tg : inf;
      rh.ray.tfar[i] = ground ? tg : rays.tmax[i];
    }
  } else {
    // Rough ground: in the BVH; but no ray goes below its lowest point, so
    // rays are cut at the plane z = min height (prunes the traversal).
    for (int i = 0; i < 16; ++i) {
      const float tb = c.ground_dz / rays.dz[i];  // ground_dz = min height - origin z
      t_ground[i] = inf;
      rh.ray.tfar[i] = (tb >= 0.0f) & (tb < rays.tmax[i]) ? tb : rays.tmax[i];
    }
  }
  CasterContext ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  ctx.segments = c.segments.data();
  ctx.kernels = &s.kernels;
  rtcIntersect16(valid, s.scene, &ctx.base, &rh);
  if (s.device->has_error.load(std::memory_order_relaxed)) s.device->throw_if_error("rtcIntersect16");

  // No geometry hit: the flat ground's t (or inf); inactive lanes: inf.
  for (int i = 0; i < 16; ++i) {
    const bool none = rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID;
    const float t = none ? t_ground[i] : rh.ray.tfar[i];
    hits.t[i] = valid[i] != 0 ? t : inf;
  }
  if (detail == HitDetail::kDepth) return;
  for (int i = 0; i < 16; ++i) {
    const unsigned g = rh.hit.geomID[i];
    HitKind kind = HitKind::kNone;
    std::uint32_t index = 0;
    if (valid[i] == 0) {
      kind = HitKind::kNone;
    } else if (g == RTC_INVALID_GEOMETRY_ID) {
      kind = t_ground[i] < inf ? HitKind::kGround : HitKind::kNone;
    } else if (g == s.cone_geom) {
      kind = HitKind::kCone;
      index = c.segments[rh.hit.primID[i]].cone;
    } else if (g == s.sphere_geom) {
      kind = HitKind::kSphere;
      index = rh.hit.primID[i];
    } else {
      kind = HitKind::kGround;
    }
    hits.kind[i] = static_cast<std::uint32_t>(kind);
    hits.index[i] = index;
  }
}

RayHit RayCaster::intersect1(const Eigen::Vector3d& dir_W, double tmax) const {
  RayPacket16 rays{};
  rays.dx[0] = static_cast<float>(dir_W.x());
  rays.dy[0] = static_cast<float>(dir_W.y());
  rays.dz[0] = static_cast<float>(dir_W.z());
  rays.tmax[0] = static_cast<float>(tmax);
  rays.active[0] = -1;
  for (int i = 1; i < 16; ++i) {
    rays.dx[i] = rays.dx[0];
    rays.dy[i] = rays.dy[0];
    rays.dz[i] = rays.dz[0];
    rays.tmax[i] = 0.0f;
    rays.active[i] = 0;
  }
  RayHits16 hits;
  intersect16(rays, hits);
  RayHit out;
  out.t = hits.t[0];
  out.kind = static_cast<HitKind>(hits.kind[0]);
  out.index = hits.index[0];
  return out;
}

// ---------------------------------------------------------------------------

ScopedFlushDenormals::ScopedFlushDenormals() : saved_csr_(0) {
#ifdef RAPPIDS_HAVE_MXCSR
  saved_csr_ = _mm_getcsr();
  _mm_setcsr(saved_csr_ | 0x8040u);  // FTZ (bit 15) | DAZ (bit 6)
#endif
}

ScopedFlushDenormals::~ScopedFlushDenormals() {
#ifdef RAPPIDS_HAVE_MXCSR
  _mm_setcsr(saved_csr_);
#endif
}

}  // namespace rappids
