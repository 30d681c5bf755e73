// The cone kernels, compiled once per instruction set (SSE2, AVX2, AVX-512)
// from ray_frustum_kernel.inc, the run-time choice among them, and the Embree
// user-geometry callbacks that unpack a ray packet and run the chosen kernel.
// Each copy is compiled inside its own namespace and `#pragma GCC target`
// region of this one file (the rest of the library keeps the portable
// baseline flags), so every copy performs the same IEEE operations: hits are
// bit-identical across ISAs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define RAPPIDS_HAVE_X86_CLONES 1  // SSE2 / AVX2 / AVX-512 copies of the cone kernel
#else
#define RAPPIDS_HAVE_X86_CLONES 0
#endif

#include "scenes/check.hpp"
#include "scenes/embree_internal.hpp"
#include "scenes/ray_frustum.hpp"

namespace rappids::embree_internal {

namespace {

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
  check::one_of("EmbreeSceneOptions.kernel_isa", requested, {"auto", "sse2", "avx2", "avx512"});
  if (!isa_supported(requested))
    check::fail_text("EmbreeSceneOptions.kernel_isa", "must be supported by this CPU", check::quoted(requested));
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
                 nullptr, nullptr, nullptr, prim, geom, inst};
    if (!kOccluded) {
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
    ConePacket p{8, pv, dx, dy, dz, tn, tf, pid, gid, iid, prim, geom, inst};
    fn(seg, p);
    for (unsigned j = 0; j < m; ++j) {
      const unsigned k = first + j;
      const bool changed = tf[j] != RTCRayN_tfar(ray, n, k);
      RTCRayN_tfar(ray, n, k) = tf[j];
      if (!kOccluded && changed) {
        RTCHitN_primID(hit, n, k) = pid[j];
        RTCHitN_geomID(hit, n, k) = gid[j];
        RTCHitN_instID(hit, n, k, 0) = iid[j];
      }
    }
  }
}

}  // namespace

ConeKernels select_cone_kernels(const std::string& requested) { return cone_kernels(resolve_isa(requested)); }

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

}  // namespace rappids::embree_internal
