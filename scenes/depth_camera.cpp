#include "scenes/depth_camera.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace rappids {
namespace {

// A 4x4 pixel tile is one 16-ray packet: a square footprint keeps the
// packet coherent (Embree traverses it together).
constexpr int kTileW = 4;
constexpr int kTileH = 4;
static_assert(kTileW * kTileH == 16, "a tile is one 16-ray packet");

/// The smallest float >= v and the largest float <= v.
float float_at_least(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
float float_at_most(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
std::int32_t float_bits(float f) {
  std::int32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

/// mm[k] = t[k] rounded to the nearest mm if min <= t[k] <= max, else 0, for
/// the 16 lanes of a tile. t >= 0 (or +inf), so the IEEE bit patterns compare
/// like the floats; min_bits / max_bits are the bounds rounded inward to
/// float, so the test is exactly min_range <= t <= max_range. Rounding is in
/// double. (SSE2 version: the compiler does not vectorise the scalar form.)
void depth_to_mm(const float* t, std::int32_t min_bits, std::int32_t max_bits, std::uint16_t* mm) {
#if defined(__SSE2__)
  const __m128i lo_b = _mm_set1_epi32(min_bits), hi_b = _mm_set1_epi32(max_bits);
  const __m128d k1000 = _mm_set1_pd(1000.0), khalf = _mm_set1_pd(0.5);
  for (int r = 0; r < 16; r += 4) {
    const __m128 tv = _mm_load_ps(t + r);
    const __m128i bits = _mm_castps_si128(tv);
    const __m128i bad = _mm_or_si128(_mm_cmplt_epi32(bits, lo_b), _mm_cmpgt_epi32(bits, hi_b));
    const __m128 z = _mm_andnot_ps(_mm_castsi128_ps(bad), tv);  // 0 where out of range
    const __m128d z01 = _mm_add_pd(_mm_mul_pd(_mm_cvtps_pd(z), k1000), khalf);
    const __m128d z23 = _mm_add_pd(_mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(z, z)), k1000), khalf);
    const __m128i v = _mm_unpacklo_epi64(_mm_cvttpd_epi32(z01), _mm_cvttpd_epi32(z23));
    // To uint16 (<= 65535) without SSE4.1's packus: bias, signed pack, unbias.
    __m128i p = _mm_packs_epi32(_mm_sub_epi32(v, _mm_set1_epi32(32768)), _mm_setzero_si128());
    p = _mm_xor_si128(p, _mm_set1_epi16(static_cast<short>(0x8000)));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(mm + r), p);
  }
#else
  for (int k = 0; k < 16; ++k) {
    const std::int32_t bits = float_bits(t[k]);
    const double z = (bits >= min_bits && bits <= max_bits) ? static_cast<double>(t[k]) : 0.0;
    mm[k] = static_cast<std::uint16_t>(static_cast<std::int32_t>(z * 1000.0 + 0.5));
  }
#endif
}

/// The noisy counterpart of depth_to_mm for 4 pixels: t[k] in range (as
/// there) gets zn = t + t^2 s normal[k] (in double), and mm[k] = zn rounded
/// to the nearest mm if keep[k] != 0 and min_z <= zn <= max_z, else 0.
void noisy_depth_to_mm(const float* t, const float* normal, const std::uint32_t* keep, double s, std::int32_t min_bits,
                       std::int32_t max_bits, double min_z, double max_z, std::uint16_t* mm) {
#if defined(__SSE2__)
  const __m128 tv = _mm_load_ps(t);
  const __m128i bits = _mm_castps_si128(tv);
  const __m128i in = _mm_andnot_si128(
      _mm_or_si128(_mm_cmplt_epi32(bits, _mm_set1_epi32(min_bits)), _mm_cmpgt_epi32(bits, _mm_set1_epi32(max_bits))),
      _mm_loadu_si128(reinterpret_cast<const __m128i*>(keep)));
  // Out of range or dropped: z = 1 (finite), masked out below.
  const __m128 inf = _mm_castsi128_ps(in);
  const __m128 zt = _mm_or_ps(_mm_and_ps(inf, tv), _mm_andnot_ps(inf, _mm_set1_ps(1.0f)));
  const __m128 nv = _mm_load_ps(normal);
  const __m128d sd = _mm_set1_pd(s), lo = _mm_set1_pd(min_z), hi = _mm_set1_pd(max_z);
  const __m128d k1000 = _mm_set1_pd(1000.0), khalf = _mm_set1_pd(0.5);
  __m128i v[2];
  for (int h = 0; h < 2; ++h) {
    const __m128 zh = h == 0 ? zt : _mm_movehl_ps(zt, zt);
    const __m128 nh = h == 0 ? nv : _mm_movehl_ps(nv, nv);
    const __m128d z = _mm_cvtps_pd(zh);
    const __m128d zn = _mm_add_pd(z, _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(z, z), sd), _mm_cvtps_pd(nh)));
    // The lanes' 32-bit in-masks widened to 64 bits.
    const __m128i inh = h == 0 ? _mm_unpacklo_epi32(in, in) : _mm_unpackhi_epi32(in, in);
    const __m128d ok = _mm_and_pd(_mm_castsi128_pd(inh), _mm_and_pd(_mm_cmpge_pd(zn, lo), _mm_cmple_pd(zn, hi)));
    v[h] = _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(_mm_and_pd(ok, zn), k1000), khalf));
  }
  const __m128i vi = _mm_unpacklo_epi64(v[0], v[1]);
  __m128i p = _mm_packs_epi32(_mm_sub_epi32(vi, _mm_set1_epi32(32768)), _mm_setzero_si128());
  p = _mm_xor_si128(p, _mm_set1_epi16(static_cast<short>(0x8000)));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(mm), p);
#else
  for (int k = 0; k < 4; ++k) {
    const std::int32_t b = float_bits(t[k]);
    const bool in = b >= min_bits && b <= max_bits && keep[k] != 0;
    const double z = in ? static_cast<double>(t[k]) : 1.0;
    const double zn = z + z * z * s * static_cast<double>(normal[k]);
    const bool ok = in && zn >= min_z && zn <= max_z;
    mm[k] = static_cast<std::uint16_t>(static_cast<std::int32_t>((ok ? zn : 0.0) * 1000.0 + 0.5));
  }
#endif
}

/// Whether any of the n (a multiple of 4) depths t is in range (the bits
/// compared as in depth_to_mm).
bool any_in_range(const float* t, int n, std::int32_t min_bits, std::int32_t max_bits) {
#if defined(__SSE2__)
  __m128i any = _mm_setzero_si128();
  for (int k = 0; k < n; k += 4) {
    const __m128i bits = _mm_castps_si128(_mm_load_ps(t + k));
    any = _mm_or_si128(any, _mm_andnot_si128(_mm_or_si128(_mm_cmplt_epi32(bits, _mm_set1_epi32(min_bits)),
                                                           _mm_cmpgt_epi32(bits, _mm_set1_epi32(max_bits))),
                                             _mm_set1_epi32(-1)));
  }
  return _mm_movemask_epi8(any) != 0;
#else
  for (int k = 0; k < n; ++k) {
    const std::int32_t b = float_bits(t[k]);
    if (b >= min_bits && b <= max_bits) return true;
  }
  return false;
#endif
}

}  // namespace

Eigen::Isometry3d DepthCameraSpec::default_X_BC() {
  Eigen::Matrix3d R_BC;
  R_BC.col(0) = -Eigen::Vector3d::UnitY();  // x_C = -y_B (right)
  R_BC.col(1) = -Eigen::Vector3d::UnitZ();  // y_C = -z_B (down)
  R_BC.col(2) = Eigen::Vector3d::UnitX();   // z_C = x_B (forward)
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_BC;
  X.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
  return X;
}

void DepthCameraSpec::validate() const {
  intrinsics.validate();
  check::require(intrinsics.min_range >= 0.001, "DepthCameraSpec.intrinsics.min_range", "must be >= 0.001 m (1 mm)",
                 intrinsics.min_range);
  check::require(intrinsics.max_range * 1000.0 <= 65535.0, "DepthCameraSpec.intrinsics.max_range",
                 "must be <= 65.535 m (uint16 mm)", intrinsics.max_range);
  check::finite("DepthCameraSpec.intrinsics.fx", intrinsics.fx);
  check::finite("DepthCameraSpec.intrinsics.fy", intrinsics.fy);
  check::finite("DepthCameraSpec.intrinsics.cx", intrinsics.cx);
  check::finite("DepthCameraSpec.intrinsics.cy", intrinsics.cy);
  const Eigen::Matrix4d X = X_BC.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      check::finite("DepthCameraSpec.X_BC(" + std::to_string(r) + ", " + std::to_string(c) + ")", X(r, c));
  const Eigen::Matrix3d R = X_BC.linear();
  const double ortho_err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  check::require(ortho_err < 1e-9, "DepthCameraSpec.X_BC", "must be a rigid transform (|R^T R - I| < 1e-9)",
                 ortho_err);
  check::require(R.determinant() > 0.0, "DepthCameraSpec.X_BC", "must be a rotation (det R > 0)", R.determinant());
  noise.validate();
  check::at_least("DepthCameraSpec.threads", threads, 1);
}

DepthCamera::DepthCamera(const DepthCameraSpec& spec) : spec_(spec) {
  spec_.validate();
  const PinholeIntrinsics& K = spec_.intrinsics;
  // Columns padded to whole tiles; padding columns are inactive.
  const std::size_t padded = static_cast<std::size_t>((K.width + kTileW - 1) / kTileW * kTileW);
  x_of_col_.assign(padded, 0.0f);
  col_active_.assign(padded, 0);
  col_x_.assign(padded, 0.0f);
  col_y_.assign(padded, 0.0f);
  col_z_.assign(padded, 0.0f);
  y_of_row_.resize(static_cast<std::size_t>(K.height));
  for (int u = 0; u < K.width; ++u) {
    x_of_col_[u] = static_cast<float>((u + 0.5 - K.cx) / K.fx);
    col_active_[u] = -1;
  }
  for (int v = 0; v < K.height; ++v) y_of_row_[v] = static_cast<float>((v + 0.5 - K.cy) / K.fy);
}

DepthImage DepthCamera::render(const EmbreeScene& scene, const Eigen::Isometry3d& X_WB, std::uint64_t frame_seed) {
  DepthImage out(spec_.intrinsics.width, spec_.intrinsics.height);
  render(scene, X_WB, frame_seed, out);
  return out;
}

void DepthCamera::make_tile_rays(int u0, const float* row_x, const float* row_y, const float* row_z,
                                 const std::int32_t* row_active, DepthPacket16& rays) const {
#if defined(__SSE2__)
  const __m128 cx = _mm_loadu_ps(col_x_.data() + u0), cy = _mm_loadu_ps(col_y_.data() + u0);
  const __m128 cz = _mm_loadu_ps(col_z_.data() + u0);
  const __m128i ca = _mm_loadu_si128(reinterpret_cast<const __m128i*>(col_active_.data() + u0));
  for (int r = 0; r < kTileH; ++r) {
    _mm_store_ps(rays.dx() + r * kTileW, _mm_add_ps(cx, _mm_set1_ps(row_x[r])));
    _mm_store_ps(rays.dy() + r * kTileW, _mm_add_ps(cy, _mm_set1_ps(row_y[r])));
    _mm_store_ps(rays.dz() + r * kTileW, _mm_add_ps(cz, _mm_set1_ps(row_z[r])));
    _mm_store_si128(reinterpret_cast<__m128i*>(rays.active() + r * kTileW),
                    _mm_and_si128(ca, _mm_set1_epi32(row_active[r])));
  }
#else
  for (int r = 0; r < kTileH; ++r) {
    for (int c = 0; c < kTileW; ++c) {
      const int k = r * kTileW + c;
      rays.dx()[k] = col_x_[u0 + c] + row_x[r];
      rays.dy()[k] = col_y_[u0 + c] + row_y[r];
      rays.dz()[k] = col_z_[u0 + c] + row_z[r];
      rays.active()[k] = col_active_[u0 + c] & row_active[r];
    }
  }
#endif
}

void DepthCamera::render_band(int band, std::uint64_t frame_seed, DepthImage& out) const {
  const PinholeIntrinsics& K = spec_.intrinsics;
  const int v0 = band * kTileH;
  const double min_z = K.min_range, max_z = K.max_range;
  const bool noisy = spec_.noise.kind != DepthNoise::Kind::kOff;
  const std::int32_t min_bits = float_bits(float_at_least(min_z));
  const std::int32_t max_bits = float_bits(float_at_most(max_z));
  // Per-row parts of the directions: y_v * c1 + c2 (c0 part is per column).
  alignas(16) float row_x[kTileH], row_y[kTileH], row_z[kTileH];
  std::int32_t row_active[kTileH];
  for (int r = 0; r < kTileH; ++r) {
    const int v = std::min(v0 + r, K.height - 1);
    const float y = y_of_row_[v];
    row_x[r] = y * frame_c1_[0] + frame_c2_[0];
    row_y[r] = y * frame_c1_[1] + frame_c2_[1];
    row_z[r] = y * frame_c1_[2] + frame_c2_[2];
    row_active[r] = v0 + r < K.height ? -1 : 0;
  }
  // The packet stays in place for the band (casts write only directions).
  DepthPacket16 rays;
  caster_.begin_depth16(rays);
  alignas(64) float hit_t[16];
  const float tmax = static_cast<float>(K.max_range);
  alignas(16) std::uint16_t mm[16];
  if (!noisy) {
    for (int u0 = 0; u0 < K.width; u0 += kTileW) {
      // d_W = R_WC (x, y, 1): its z_C component is 1, so t along d is z-depth.
      make_tile_rays(u0, row_x, row_y, row_z, row_active, rays);
      caster_.intersect_depth16(rays, tmax, hit_t);
      depth_to_mm(hit_t, min_bits, max_bits, mm);
      const int cols = std::min(kTileW, K.width - u0);
      for (int r = 0; r < kTileH && v0 + r < K.height; ++r) {
        std::uint16_t* dst = &out.mm[static_cast<std::size_t>(v0 + r) * K.width + u0];
        if (cols == kTileW) std::memcpy(dst, &mm[r * kTileW], kTileW * sizeof(std::uint16_t));  // inlined
        else std::memcpy(dst, &mm[r * kTileW], static_cast<std::size_t>(cols) * sizeof(std::uint16_t));
      }
    }
    return;
  }
  // Noisy: the band is cast in chunks of kChunk columns into t, then each
  // row of the chunk gets its noise in groups of DepthNoiseRow::kGroup pixels
  // (groups without a return, e.g. sky, need no draws).
  static_assert(kTileH == 4, "one noise stream per row of the band");
  const DepthNoiseRow noise_rows[kTileH] = {
      DepthNoiseRow(spec_.noise, K.fx, frame_seed, v0 + 0), DepthNoiseRow(spec_.noise, K.fx, frame_seed, v0 + 1),
      DepthNoiseRow(spec_.noise, K.fx, frame_seed, v0 + 2), DepthNoiseRow(spec_.noise, K.fx, frame_seed, v0 + 3)};
  constexpr int kGroup = DepthNoiseRow::kGroup;
  constexpr int kChunk = 256;
  static_assert(kChunk % kGroup == 0 && kGroup % kTileW == 0, "chunks of whole groups of whole tiles");
  alignas(16) float t[kTileH][kChunk];
  alignas(16) std::uint16_t row_mm[kChunk];
  alignas(16) float normal[kGroup];
  alignas(16) std::uint32_t keep[kGroup];
  for (int c0 = 0; c0 < K.width; c0 += kChunk) {
    const int n = std::min(kChunk, K.width - c0);
    const int n_groups = (n + kGroup - 1) / kGroup;
    for (int u = 0; u < n_groups * kGroup; u += kTileW) {
      if (u >= n) {  // padding tiles of the last group: no ray
        for (int r = 0; r < kTileH; ++r)
          for (int c = 0; c < kTileW; ++c) t[r][u + c] = std::numeric_limits<float>::infinity();
        continue;
      }
      make_tile_rays(c0 + u, row_x, row_y, row_z, row_active, rays);
      caster_.intersect_depth16(rays, tmax, hit_t);
      for (int r = 0; r < kTileH; ++r) std::memcpy(&t[r][u], &hit_t[r * kTileW], kTileW * sizeof(float));
    }
    for (int r = 0; r < kTileH && v0 + r < K.height; ++r) {
      const DepthNoiseRow& noise = noise_rows[r];
      const double s = noise.sigma_per_z2();
      for (int g = 0; g < n_groups * kGroup; g += kGroup) {
        if (!any_in_range(&t[r][g], kGroup, min_bits, max_bits)) {  // e.g. sky: no draws needed
          std::memset(&row_mm[g], 0, kGroup * sizeof(std::uint16_t));
          continue;
        }
        noise.draws(c0 + g, normal, keep);
        for (int k = 0; k < kGroup; k += 4)
          noisy_depth_to_mm(&t[r][g + k], &normal[k], &keep[k], s, min_bits, max_bits, min_z, max_z, &row_mm[g + k]);
      }
      std::memcpy(&out.mm[static_cast<std::size_t>(v0 + r) * K.width + c0], row_mm,
                  static_cast<std::size_t>(n) * sizeof(std::uint16_t));
    }
  }
}

void DepthCamera::render(const EmbreeScene& scene, const Eigen::Isometry3d& X_WB, std::uint64_t frame_seed,
                         DepthImage& out) {
  if (!X_WB.matrix().allFinite()) throw std::invalid_argument("DepthCamera::render: X_WB is not finite");
  const PinholeIntrinsics& K = spec_.intrinsics;
  if (out.width != K.width || out.height != K.height ||
      out.mm.size() != static_cast<std::size_t>(K.width) * K.height) {
    out = DepthImage(K.width, K.height);
  }
  const Eigen::Isometry3d X_WC = camera_pose(X_WB);
  caster_.reset(scene, X_WC.translation());
  const Eigen::Matrix3f R_WC = X_WC.linear().cast<float>();
  for (int i = 0; i < 3; ++i) {
    frame_c1_[i] = R_WC(i, 1);
    frame_c2_[i] = R_WC(i, 2);
  }
  for (std::size_t u = 0; u < x_of_col_.size(); ++u) {
    col_x_[u] = x_of_col_[u] * R_WC(0, 0);
    col_y_[u] = x_of_col_[u] * R_WC(1, 0);
    col_z_[u] = x_of_col_[u] * R_WC(2, 0);
  }
  const int bands = (K.height + kTileH - 1) / kTileH;
  if (spec_.threads == 1) {
    ScopedFlushDenormals ftz;
    for (int b = 0; b < bands; ++b) render_band(b, frame_seed, out);
    return;
  }
  std::exception_ptr error;
#pragma omp parallel num_threads(spec_.threads)
  {
    ScopedFlushDenormals ftz;
#pragma omp for schedule(dynamic, 1)
    for (int b = 0; b < bands; ++b) {
      try {
        render_band(b, frame_seed, out);
      } catch (...) {
#pragma omp critical(rappids_depth_camera_error)
        if (!error) error = std::current_exception();
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace rappids
