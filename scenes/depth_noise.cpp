#include "scenes/depth_noise.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "scenes/check.hpp"
#include "scenes/random.hpp"

namespace rappids {

void DepthNoise::validate() const { fields::validate(*this, "DepthNoise"); }

double DepthNoise::sigma_z(double z, double fx) const {
  if (kind == Kind::kOff) return 0.0;
  return z * z * sigma_disparity_px / (fx * baseline_m);
}

DepthNoise::Kind DepthNoise::parse_kind(const std::string& name) {
  Kind k{};
  if (!fields::value_of(kKindNames, name, k))
    throw std::invalid_argument("DepthNoise.kind is invalid: \"" + name + "\" (valid: off, stereo)");
  return k;
}

const char* DepthNoise::kind_name(Kind kind) {
  const char* name = fields::name_of(kKindNames, kind);
  return name ? name : "?";
}

namespace {

// Box-Muller in float (Cephes' logf, sinf and cosf polynomials, |x| <= pi/4
// for the trig ones). box_muller() is the scalar form, draws() the SSE2 form
// of the same operations in the same order (-ffp-contract=off: no FMA), so
// both give the same bits.
constexpr float kLog[9] = {7.0376836292E-2f, -1.1514610310E-1f, 1.1676998740E-1f, -1.2420140846E-1f,
                           1.4249322787E-1f, -1.6668057665E-1f, 2.0000714765E-1f, -2.4999993993E-1f,
                           3.3333331174E-1f};
constexpr float kSqrtHalf = 0.707106781186547524f;
constexpr float kLn2Lo = -2.12194440e-4f, kLn2Hi = 0.693359375f;
constexpr float kSin[3] = {-1.9515295891E-4f, 8.3321608736E-3f, -1.6666654611E-1f};
constexpr float kCos[3] = {2.443315711809948E-5f, -1.388731625493765E-3f, 4.166664568298827E-2f};
constexpr float kAngleStep = 1.8725351414619535e-07f;  // pi / 2^24 [rad]

std::uint32_t float_bits(float f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
float bits_float(std::uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

}  // namespace

void box_muller(std::uint32_t a, std::uint32_t b, float& n0, float& n1) {
  // ln u1, u1 = (2 (a >> 9) + 1) 2^-24: u1 = x 2^e with x in [sqrt(1/2), sqrt(2)).
  const float u1 = static_cast<float>(static_cast<std::int32_t>(((a >> 9) << 1) | 1u)) * 0x1.0p-24f;
  const std::uint32_t ub = float_bits(u1);
  float e = static_cast<float>(static_cast<std::int32_t>(ub >> 23) - 126);
  float x = bits_float((ub & 0x007fffffu) | 0x3f000000u);  // in [0.5, 1)
  if (x < kSqrtHalf) {
    e = e - 1.0f;
    x = x + x - 1.0f;
  } else {
    x = x - 1.0f;
  }
  const float z = x * x;
  float y = kLog[0];
  for (int i = 1; i < 9; ++i) y = y * x + kLog[i];
  y = y * x * z;
  y = y + e * kLn2Lo;
  y = y - 0.5f * z;
  float ln = x + y;
  ln = ln + e * kLn2Hi;
  const float r = std::sqrt(-2.0f * ln);
  // The angle: quadrant q = top 2 of b's 24 high bits, the rest an odd
  // offset t in (-2^22, 2^22) from the quadrant's centre, |xa| < pi/4.
  const std::uint32_t m = b >> 8;
  const std::uint32_t q = m >> 22;
  const float xa = static_cast<float>(static_cast<std::int32_t>(((m & 0x3fffffu) << 1) | 1u) - (1 << 22)) * kAngleStep;
  const float za = xa * xa;
  const float s = ((kSin[0] * za + kSin[1]) * za + kSin[2]) * za * xa + xa;
  const float c = ((kCos[0] * za + kCos[1]) * za + kCos[2]) * za * za - 0.5f * za + 1.0f;
  // Rotate (c, s) by q quarter turns.
  float cq = (q & 1u) ? -s : c, sq = (q & 1u) ? c : s;
  if (q & 2u) {
    cq = -cq;
    sq = -sq;
  }
  n0 = r * cq;
  n1 = r * sq;
}

#if defined(__SSE2__)
namespace {
/// box_muller() on four pairs of words (a, b) at once: n0, n1 lane by lane.
inline void box_muller4(__m128i av, __m128i bv, __m128& n0, __m128& n1) {
  const __m128i one = _mm_set1_epi32(1);
  const __m128 onef = _mm_set1_ps(1.0f);
  const __m128 u1 = _mm_mul_ps(_mm_cvtepi32_ps(_mm_or_si128(_mm_slli_epi32(_mm_srli_epi32(av, 9), 1), one)),
                               _mm_set1_ps(0x1.0p-24f));
  const __m128i ub = _mm_castps_si128(u1);
  __m128 e = _mm_cvtepi32_ps(_mm_sub_epi32(_mm_srli_epi32(ub, 23), _mm_set1_epi32(126)));
  __m128 x = _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(ub, _mm_set1_epi32(0x007fffff)), _mm_set1_epi32(0x3f000000)));
  const __m128 small = _mm_cmplt_ps(x, _mm_set1_ps(kSqrtHalf));
  e = _mm_sub_ps(e, _mm_and_ps(small, onef));
  x = _mm_sub_ps(_mm_add_ps(x, _mm_and_ps(small, x)), onef);  // x + x - 1 or x - 1
  const __m128 z = _mm_mul_ps(x, x);
  __m128 y = _mm_set1_ps(kLog[0]);
  for (int i = 1; i < 9; ++i) y = _mm_add_ps(_mm_mul_ps(y, x), _mm_set1_ps(kLog[i]));
  y = _mm_mul_ps(_mm_mul_ps(y, x), z);
  y = _mm_add_ps(y, _mm_mul_ps(e, _mm_set1_ps(kLn2Lo)));
  y = _mm_sub_ps(y, _mm_mul_ps(_mm_set1_ps(0.5f), z));
  __m128 ln = _mm_add_ps(x, y);
  ln = _mm_add_ps(ln, _mm_mul_ps(e, _mm_set1_ps(kLn2Hi)));
  const __m128 r = _mm_sqrt_ps(_mm_mul_ps(_mm_set1_ps(-2.0f), ln));
  const __m128i m = _mm_srli_epi32(bv, 8);
  const __m128i q = _mm_srli_epi32(m, 22);
  const __m128i t = _mm_sub_epi32(_mm_or_si128(_mm_slli_epi32(_mm_and_si128(m, _mm_set1_epi32(0x3fffff)), 1), one),
                                  _mm_set1_epi32(1 << 22));
  const __m128 xa = _mm_mul_ps(_mm_cvtepi32_ps(t), _mm_set1_ps(kAngleStep));
  const __m128 za = _mm_mul_ps(xa, xa);
  __m128 ps = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(kSin[0]), za), _mm_set1_ps(kSin[1]));
  ps = _mm_add_ps(_mm_mul_ps(ps, za), _mm_set1_ps(kSin[2]));
  const __m128 s = _mm_add_ps(_mm_mul_ps(_mm_mul_ps(ps, za), xa), xa);
  __m128 pc = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(kCos[0]), za), _mm_set1_ps(kCos[1]));
  pc = _mm_add_ps(_mm_mul_ps(pc, za), _mm_set1_ps(kCos[2]));
  const __m128 c = _mm_add_ps(_mm_sub_ps(_mm_mul_ps(_mm_mul_ps(pc, za), za), _mm_mul_ps(_mm_set1_ps(0.5f), za)), onef);
  const __m128 odd = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(q, one), one));
  const __m128 sign = _mm_castsi128_ps(_mm_slli_epi32(_mm_srli_epi32(q, 1), 31));
  const __m128 negs = _mm_xor_ps(s, _mm_set1_ps(-0.0f));
  const __m128 cq = _mm_xor_ps(_mm_or_ps(_mm_and_ps(odd, negs), _mm_andnot_ps(odd, c)), sign);
  const __m128 sq = _mm_xor_ps(_mm_or_ps(_mm_and_ps(odd, c), _mm_andnot_ps(odd, s)), sign);
  n0 = _mm_mul_ps(r, cq);
  n1 = _mm_mul_ps(r, sq);
}
/// Two 64-bit words as one vector, without a round trip through memory.
inline __m128i two_words(std::uint64_t lo, std::uint64_t hi) {
  return _mm_unpacklo_epi64(_mm_cvtsi64_si128(static_cast<long long>(lo)), _mm_cvtsi64_si128(static_cast<long long>(hi)));
}
}  // namespace
#endif

#if defined(__x86_64__) && defined(__GNUC__)
#define RAPPIDS_NOISE_X86_CLONES 1  // AVX2 / AVX-512 copies of draws()
namespace {

/// box_muller4() on eight pairs (AVX2): the same operations lane by lane.
__attribute__((target("avx2"), always_inline)) inline void box_muller8(__m256i av, __m256i bv, __m256& n0,
                                                                         __m256& n1) {
  const __m256i one = _mm256_set1_epi32(1);
  const __m256 onef = _mm256_set1_ps(1.0f);
  const __m256 u1 = _mm256_mul_ps(
      _mm256_cvtepi32_ps(_mm256_or_si256(_mm256_slli_epi32(_mm256_srli_epi32(av, 9), 1), one)),
      _mm256_set1_ps(0x1.0p-24f));
  const __m256i ub = _mm256_castps_si256(u1);
  __m256 e = _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(ub, 23), _mm256_set1_epi32(126)));
  __m256 x = _mm256_castsi256_ps(
      _mm256_or_si256(_mm256_and_si256(ub, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f000000)));
  const __m256 small = _mm256_cmp_ps(x, _mm256_set1_ps(kSqrtHalf), _CMP_LT_OS);
  e = _mm256_sub_ps(e, _mm256_and_ps(small, onef));
  x = _mm256_sub_ps(_mm256_add_ps(x, _mm256_and_ps(small, x)), onef);
  const __m256 z = _mm256_mul_ps(x, x);
  __m256 y = _mm256_set1_ps(kLog[0]);
  for (int i = 1; i < 9; ++i) y = _mm256_add_ps(_mm256_mul_ps(y, x), _mm256_set1_ps(kLog[i]));
  y = _mm256_mul_ps(_mm256_mul_ps(y, x), z);
  y = _mm256_add_ps(y, _mm256_mul_ps(e, _mm256_set1_ps(kLn2Lo)));
  y = _mm256_sub_ps(y, _mm256_mul_ps(_mm256_set1_ps(0.5f), z));
  __m256 ln = _mm256_add_ps(x, y);
  ln = _mm256_add_ps(ln, _mm256_mul_ps(e, _mm256_set1_ps(kLn2Hi)));
  const __m256 r = _mm256_sqrt_ps(_mm256_mul_ps(_mm256_set1_ps(-2.0f), ln));
  const __m256i m = _mm256_srli_epi32(bv, 8);
  const __m256i q = _mm256_srli_epi32(m, 22);
  const __m256i t = _mm256_sub_epi32(
      _mm256_or_si256(_mm256_slli_epi32(_mm256_and_si256(m, _mm256_set1_epi32(0x3fffff)), 1), one),
      _mm256_set1_epi32(1 << 22));
  const __m256 xa = _mm256_mul_ps(_mm256_cvtepi32_ps(t), _mm256_set1_ps(kAngleStep));
  const __m256 za = _mm256_mul_ps(xa, xa);
  __m256 ps = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(kSin[0]), za), _mm256_set1_ps(kSin[1]));
  ps = _mm256_add_ps(_mm256_mul_ps(ps, za), _mm256_set1_ps(kSin[2]));
  const __m256 s = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(ps, za), xa), xa);
  __m256 pc = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(kCos[0]), za), _mm256_set1_ps(kCos[1]));
  pc = _mm256_add_ps(_mm256_mul_ps(pc, za), _mm256_set1_ps(kCos[2]));
  const __m256 c =
      _mm256_add_ps(_mm256_sub_ps(_mm256_mul_ps(_mm256_mul_ps(pc, za), za), _mm256_mul_ps(_mm256_set1_ps(0.5f), za)),
                    onef);
  const __m256 odd = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(q, one), one));
  const __m256 sign = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_srli_epi32(q, 1), 31));
  const __m256 negs = _mm256_xor_ps(s, _mm256_set1_ps(-0.0f));
  const __m256 cq = _mm256_xor_ps(_mm256_or_ps(_mm256_and_ps(odd, negs), _mm256_andnot_ps(odd, c)), sign);
  const __m256 sq = _mm256_xor_ps(_mm256_or_ps(_mm256_and_ps(odd, c), _mm256_andnot_ps(odd, s)), sign);
  n0 = _mm256_mul_ps(r, cq);
  n1 = _mm256_mul_ps(r, sq);
}

/// Sixteen pixels from the words of their even (we) and odd (wo) columns,
/// split into 32-bit halves (lanes j: pixels 2j and 2j + 1): keep and
/// normal in pixel order.
__attribute__((target("avx2"), always_inline)) inline void finish16(__m256i hi_e, __m256i hi_o, __m256i lo_e,
                                                                      __m256i lo_o, std::uint32_t threshold,
                                                                      bool all_drop, float* normal,
                                                                      std::uint32_t* keep) {
  const __m256i bias = _mm256_set1_epi32(static_cast<int>(0x80000000u));
  const __m256i thr = _mm256_xor_si256(_mm256_set1_epi32(static_cast<int>(threshold)), bias);
  const __m256i ones = _mm256_set1_epi32(-1);
  // Dropout if low word < threshold (unsigned): keep = ~dropout.
  __m256i de = _mm256_cmpgt_epi32(thr, _mm256_xor_si256(lo_e, bias));
  __m256i dz = _mm256_cmpgt_epi32(thr, _mm256_xor_si256(lo_o, bias));
  if (all_drop) de = dz = ones;
  const __m256i ke = _mm256_xor_si256(de, ones), ko = _mm256_xor_si256(dz, ones);
  const __m256i klo = _mm256_unpacklo_epi32(ke, ko), khi = _mm256_unpackhi_epi32(ke, ko);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(keep), _mm256_permute2x128_si256(klo, khi, 0x20));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(keep + 8), _mm256_permute2x128_si256(klo, khi, 0x31));
  __m256 n0, n1;
  box_muller8(hi_e, hi_o, n0, n1);
  const __m256 nlo = _mm256_unpacklo_ps(n0, n1), nhi = _mm256_unpackhi_ps(n0, n1);
  _mm256_storeu_ps(normal, _mm256_permute2f128_ps(nlo, nhi, 0x20));
  _mm256_storeu_ps(normal + 8, _mm256_permute2f128_ps(nlo, nhi, 0x31));
}

constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;  // SplitMix64's increment

/// AVX2: the words one by one (no 64-bit vector multiply), Box-Muller eight pairs at once.
__attribute__((target("avx2"))) void draws_avx2(std::uint64_t row_seed, std::uint64_t threshold, int col0,
                                                int n, float* normal, std::uint32_t* keep) {
  const bool all_drop = threshold > 0xFFFFFFFFULL;
  for (int g = 0; g < n; g += 16) {
    alignas(32) std::uint32_t he[8], ho[8], le[8], lo[8];
    for (int j = 0; j < 8; ++j) {
      const std::uint64_t c = static_cast<std::uint64_t>(col0 + g + 2 * j);
      const std::uint64_t we = mix64(row_seed + c * kGamma), wo = mix64(row_seed + (c + 1) * kGamma);
      he[j] = static_cast<std::uint32_t>(we >> 32);
      ho[j] = static_cast<std::uint32_t>(wo >> 32);
      le[j] = static_cast<std::uint32_t>(we);
      lo[j] = static_cast<std::uint32_t>(wo);
    }
    finish16(_mm256_load_si256(reinterpret_cast<const __m256i*>(he)),
             _mm256_load_si256(reinterpret_cast<const __m256i*>(ho)),
             _mm256_load_si256(reinterpret_cast<const __m256i*>(le)),
             _mm256_load_si256(reinterpret_cast<const __m256i*>(lo)), static_cast<std::uint32_t>(threshold), all_drop,
             normal + g, keep + g);
  }
}

// (GCC vector extensions rather than _mm512_* intrinsics, which trip a false
// -Wuninitialized in GCC 12.)
typedef std::uint64_t U64x8 __attribute__((vector_size(64)));
typedef std::uint32_t U32x8 __attribute__((vector_size(32)));

/// SplitMix64's mix64 on eight 64-bit lanes (AVX-512DQ's 64-bit multiply).
__attribute__((target("avx512f,avx512dq,avx512vl,avx2"), always_inline)) inline U64x8 mix64x8(U64x8 z) {
  z += kGamma;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

__attribute__((target("avx512f,avx512dq,avx512vl,avx2"), always_inline)) inline __m256i low_halves(U64x8 w) {
  const U32x8 v = __builtin_convertvector(w, U32x8);
  __m256i out;
  std::memcpy(&out, &v, sizeof out);
  return out;
}

/// AVX-512: the words of eight even and eight odd columns at once.
__attribute__((target("avx512f,avx512dq,avx512vl,avx2"))) void draws_avx512(std::uint64_t row_seed,
                                                                             std::uint64_t threshold, int col0,
                                                                             int n, float* normal,
                                                                             std::uint32_t* keep) {
  const bool all_drop = threshold > 0xFFFFFFFFULL;
  // (2j) gamma and (2j + 1) gamma, mod 2^64.
  const U64x8 k_even = {0, 2 * kGamma, 4 * kGamma, 6 * kGamma, 8 * kGamma, 10 * kGamma, 12 * kGamma, 14 * kGamma};
  const U64x8 k_odd = k_even + kGamma;
  for (int g = 0; g < n; g += 16) {
    const std::uint64_t base = row_seed + static_cast<std::uint64_t>(col0 + g) * kGamma;
    const U64x8 we = mix64x8(base + k_even), wo = mix64x8(base + k_odd);
    finish16(low_halves(we >> 32), low_halves(wo >> 32), low_halves(we), low_halves(wo),
             static_cast<std::uint32_t>(threshold), all_drop, normal + g, keep + g);
  }
}

bool cpu_supports(DepthNoiseRow::Simd simd) {
  __builtin_cpu_init();
  switch (simd) {
    case DepthNoiseRow::Simd::kAvx2: return __builtin_cpu_supports("avx2");
    case DepthNoiseRow::Simd::kAvx512:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
    default: return true;
  }
}

}  // namespace
#else
#define RAPPIDS_NOISE_X86_CLONES 0
#endif

bool DepthNoiseRow::supported(Simd simd) {
  switch (simd) {
    case Simd::kAuto:
    case Simd::kScalar: return true;
#if defined(__SSE2__) && defined(__x86_64__)
    case Simd::kSse2: return true;
#endif
#if RAPPIDS_NOISE_X86_CLONES
    case Simd::kAvx2:
    case Simd::kAvx512: return cpu_supports(simd);
#endif
    default: return false;
  }
}

namespace {
DepthNoiseRow::Simd widest_simd() {
  using S = DepthNoiseRow::Simd;
  for (const S s : {S::kAvx512, S::kAvx2, S::kSse2})
    if (DepthNoiseRow::supported(s)) return s;
  return S::kScalar;
}
}  // namespace

void DepthNoiseRow::draws(int col0, float* normal, std::uint32_t* keep, Simd simd) const {
  static_assert(kGroup % 16 == 0, "whole SSE2 vectors of four, AVX2 vectors of eight Box-Muller pairs");
  if (simd == Simd::kAuto) simd = simd_;
#if RAPPIDS_NOISE_X86_CLONES
  if (simd == Simd::kAvx512) {
    draws_avx512(row_seed_, dropout_threshold_, col0, kGroup, normal, keep);
    return;
  }
  if (simd == Simd::kAvx2) {
    draws_avx2(row_seed_, dropout_threshold_, col0, kGroup, normal, keep);
    return;
  }
#endif
#if defined(__SSE2__) && defined(__x86_64__)
  if (simd != Simd::kScalar) {
    // Dropout if the low word < threshold, unsigned: compared signed after
    // flipping the top bit of both sides (threshold 2^32: every pixel).
    const bool all_drop = dropout_threshold_ > 0xFFFFFFFFULL;
    const __m128i bias = _mm_set1_epi32(static_cast<int>(0x80000000u));
    const __m128i thr = _mm_xor_si128(_mm_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(dropout_threshold_))), bias);
    for (int g = 0; g < kGroup; g += 8) {
      const int c = col0 + g;
      // w[k] = [lo, hi] of pixel c + k's word; h = the high halves, l the low.
      const __m128 v01 = _mm_castsi128_ps(two_words(word(c + 0), word(c + 1)));
      const __m128 v23 = _mm_castsi128_ps(two_words(word(c + 2), word(c + 3)));
      const __m128 v45 = _mm_castsi128_ps(two_words(word(c + 4), word(c + 5)));
      const __m128 v67 = _mm_castsi128_ps(two_words(word(c + 6), word(c + 7)));
      const __m128 h0 = _mm_shuffle_ps(v01, v23, _MM_SHUFFLE(3, 1, 3, 1));  // hi of pixels 0..3
      const __m128 h1 = _mm_shuffle_ps(v45, v67, _MM_SHUFFLE(3, 1, 3, 1));  // 4..7
      const __m128i l0 = _mm_castps_si128(_mm_shuffle_ps(v01, v23, _MM_SHUFFLE(2, 0, 2, 0)));
      const __m128i l1 = _mm_castps_si128(_mm_shuffle_ps(v45, v67, _MM_SHUFFLE(2, 0, 2, 0)));
      const __m128i av = _mm_castps_si128(_mm_shuffle_ps(h0, h1, _MM_SHUFFLE(2, 0, 2, 0)));  // pixels 0, 2, 4, 6
      const __m128i bv = _mm_castps_si128(_mm_shuffle_ps(h0, h1, _MM_SHUFFLE(3, 1, 3, 1)));  // 1, 3, 5, 7
      __m128i k0 = _mm_cmplt_epi32(_mm_xor_si128(l0, bias), thr), k1 = _mm_cmplt_epi32(_mm_xor_si128(l1, bias), thr);
      if (all_drop) k0 = k1 = _mm_set1_epi32(-1);
      const __m128i ones = _mm_set1_epi32(-1);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(keep + g), _mm_xor_si128(k0, ones));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(keep + g + 4), _mm_xor_si128(k1, ones));
      __m128 n0, n1;
      box_muller4(av, bv, n0, n1);
      _mm_storeu_ps(normal + g, _mm_unpacklo_ps(n0, n1));
      _mm_storeu_ps(normal + g + 4, _mm_unpackhi_ps(n0, n1));
    }
    return;
  }
#endif
  for (int k = 0; k < kGroup; k += 2) {
    const std::uint64_t w0 = word(col0 + k), w1 = word(col0 + k + 1);
    keep[k] = (w0 & 0xFFFFFFFFULL) < dropout_threshold_ ? 0u : ~0u;
    keep[k + 1] = (w1 & 0xFFFFFFFFULL) < dropout_threshold_ ? 0u : ~0u;
    box_muller(static_cast<std::uint32_t>(w0 >> 32), static_cast<std::uint32_t>(w1 >> 32), normal[k], normal[k + 1]);
  }
}

DepthNoiseRow::DepthNoiseRow(const DepthNoise& noise, double fx, std::uint64_t frame_seed, int row)
    : row_seed_(derive_seed({frame_seed, purpose(SeedPurpose::kDepthNoise), static_cast<std::uint64_t>(row)})),
      simd_(widest_simd()),
      on_(noise.kind == DepthNoise::Kind::kStereo),
      sigma_per_z2_(noise.sigma_disparity_px / (fx * noise.baseline_m)),
      dropout_threshold_(static_cast<std::uint64_t>(std::ldexp(noise.dropout_probability, 32))) {}

}  // namespace rappids
