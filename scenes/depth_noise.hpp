#pragma once
// Stereo-like depth noise (Intel D435i-like): Gaussian z-noise whose standard
// deviation grows with z^2,
//   sigma_z = z^2 * sigma_disparity_px / (fx * baseline_m),
// plus random dropout of pixels (they read 0, "no return").
//
// Random numbers: the noise of pixel (col, row) of a frame is a pure
// function of (frame_seed, row, col): pixel col's 64-bit word is the col-th
// output of SplitMix64 seeded with derive_seed({frame_seed,
// purpose(kDepthNoise), row}). So it does not depend on thread count or on
// the order pixels are processed in. A word's low 32 bits decide dropout;
// the high 32 bits of the words of columns 2k and 2k + 1 give those two
// pixels' normal deviates by Box-Muller (box_muller(); tails truncated at
// 5.77 sigma), evaluated four pairs at a time in SSE2, eight in AVX2 and
// AVX-512 (AVX-512 also computes the SplitMix64 words eight at a time); all
// give the same bits. (Until issue 13 the high bits gave one deviate each by
// the inverse normal CDF: 3x the cost.)
#include <array>
#include <cstdint>
#include <string>

#include "scenes/fields.hpp"
#include "scenes/random.hpp"

namespace rappids {

struct DepthNoise {
  enum class Kind { kOff, kStereo };
  /// Kind's names in suite files and run.json.
  static constexpr fields::Named<Kind> kKindNames[] = {{Kind::kOff, "off"}, {Kind::kStereo, "stereo"}};
  Kind kind = Kind::kOff;             ///< off: exact depth (the default)
  double sigma_disparity_px = 0.08;   ///< stereo matching noise, 1 sigma [px]
  double baseline_m = 0.05;           ///< stereo baseline [m] (D435i: 50 mm)
  double dropout_probability = 0.01;  ///< chance a returning pixel reads 0

  /// What each field must be: the one list validate(), the suite parser
  /// (`episode.camera`, where `kind` is `noise`) and run.json (`camera`) use
  /// (scenes/fields.hpp).
  static constexpr auto field_table() {
    using N = DepthNoise;
    using namespace fields;
    return std::array{
        choice<&N::kind>("kind", kKindNames).suite_key("noise").json_key("noise"),
        number("sigma_disparity_px", &N::sigma_disparity_px, non_negative(), "px"),
        number("baseline_m", &N::baseline_m, positive(), "m"),
        number("dropout_probability", &N::dropout_probability, closed(0, 1)),
    };
  }
  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;

  /// 1-sigma z-noise [m] at z-depth z [m] for focal length fx [px]
  /// (0 when kind is off).
  double sigma_z(double z, double fx) const;

  static Kind parse_kind(const std::string& name);  ///< "off" | "stereo"; throws std::invalid_argument
  static const char* kind_name(Kind kind);
};

/// Box-Muller: two independent standard normal deviates from two 32-bit
/// random words, in float, by polynomial log, sin and cos (no libm: the same
/// bits on every platform; the SSE2 path of DepthNoiseRow::draws computes
/// exactly these operations). u1 = (2 (a >> 9) + 1) 2^-24 in (0, 1), so
/// |n| <= sqrt(-2 ln 2^-24) = 5.77; the angle is (b >> 8) in 2^24 equal
/// steps of a turn. n0 = sqrt(-2 ln u1) cos(angle), n1 = ... sin(angle).
void box_muller(std::uint32_t a, std::uint32_t b, float& n0, float& n1);

/// The noise of one image row of one frame (see the header comment).
class DepthNoiseRow {
 public:
  DepthNoiseRow(const DepthNoise& noise, double fx, std::uint64_t frame_seed, int row);
  /// The reported z-depth [m] of pixel `col` whose true z-depth is z > 0 [m];
  /// 0 if the pixel drops out. With kind off, returns z unchanged.
  double apply(double z, int col) const {
    if (!on_) return z;
    const PixelNoise p = pixel(col);
    return p.dropout ? 0.0 : z + z * z * sigma_per_z2_ * static_cast<double>(p.normal);
  }

  /// The draws of pixel `col`: apply(z, col) is 0 if `dropout`, else
  /// z + z^2 * sigma_per_z2() * normal.
  struct PixelNoise {
    float normal;
    bool dropout;
  };
  /// One pixel's draws (the reference; the renderer uses draws()).
  PixelNoise pixel(int col) const {
    const int c0 = col & ~1;  // the Box-Muller pair (c0, c0 + 1)
    const std::uint64_t w0 = word(c0), w1 = word(c0 + 1);
    float n0, n1;
    box_muller(static_cast<std::uint32_t>(w0 >> 32), static_cast<std::uint32_t>(w1 >> 32), n0, n1);
    const std::uint64_t w = (col & 1) ? w1 : w0;
    return {(col & 1) ? n1 : n0, (w & 0xFFFFFFFFULL) < dropout_threshold_};
  }
  /// The draws of pixels [col0, col0 + kGroup) (col0 a multiple of kGroup):
  /// normal[k] and keep[k] (0 if pixel col0 + k drops out, else ~0u), the
  /// same values as pixel(col0 + k). SSE2 (x86-64) where available.
  static constexpr int kGroup = 32;
  void draws(int col0, float* normal, std::uint32_t* keep) const { draws(col0, normal, keep, simd_); }
  /// The instruction sets draws() can use; every one gives the same bits
  /// (the same IEEE float operations in the same order, wider registers).
  /// kAuto: the widest this CPU supports (the default).
  enum class Simd { kAuto, kScalar, kSse2, kAvx2, kAvx512 };
  /// Whether this build and CPU can run `simd` (kAuto and kScalar: always).
  static bool supported(Simd simd);
  /// draws() with a chosen instruction set (for tests; must be supported).
  void draws(int col0, float* normal, std::uint32_t* keep, Simd simd) const;

  /// sigma_disparity / (fx * baseline) [1/m]: sigma_z = z^2 * sigma_per_z2.
  double sigma_per_z2() const { return sigma_per_z2_; }

 private:
  /// The 64-bit random word of pixel `col`: output `col` of SplitMix64 seeded
  /// with the row seed (mix64 adds the golden gamma once more itself). Its
  /// high 32 bits feed Box-Muller, its low 32 bits decide dropout.
  std::uint64_t word(int col) const {
    return mix64(row_seed_ + static_cast<std::uint64_t>(col) * 0x9e3779b97f4a7c15ULL);
  }

  std::uint64_t row_seed_;
  Simd simd_;               // resolved: never kAuto
  bool on_;
  double sigma_per_z2_;     // sigma_disparity / (fx * baseline) [1/m]
  std::uint64_t dropout_threshold_;  // dropout if low 32 bits < threshold (2^32 * p)
};

}  // namespace rappids
