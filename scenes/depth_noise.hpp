#pragma once
// Stereo-like depth noise (Intel D435i-like): Gaussian z-noise whose standard
// deviation grows with z^2,
//   sigma_z = z^2 * sigma_disparity_px / (fx * baseline_m),
// plus random dropout of pixels (they read 0, "no return").
//
// Random numbers: the noise of pixel (col, row) of a frame is a pure
// function of (frame_seed, row, col): the col-th output of SplitMix64 seeded
// with derive_seed({frame_seed, purpose(kDepthNoise), row}). So it does not
// depend on thread count or on the order pixels are processed in. The 64-bit
// output's low 32 bits decide dropout, its high 32 bits give the normal
// deviate by the inverse normal CDF (tails truncated at about 6.2 sigma).
#include <cstdint>
#include <string>

#include "scenes/random.hpp"

namespace rappids {

struct DepthNoise {
  enum class Kind { kOff, kStereo };
  Kind kind = Kind::kOff;             ///< off: exact depth (the default)
  double sigma_disparity_px = 0.08;   ///< stereo matching noise, 1 sigma [px]
  double baseline_m = 0.05;           ///< stereo baseline [m] (D435i: 50 mm)
  double dropout_probability = 0.01;  ///< chance a returning pixel reads 0, in [0, 1]

  /// Throws std::invalid_argument naming the bad field and value.
  void validate() const;

  /// 1-sigma z-noise [m] at z-depth z [m] for focal length fx [px]
  /// (0 when kind is off).
  double sigma_z(double z, double fx) const;

  static Kind parse_kind(const std::string& name);  ///< "off" | "stereo"; throws std::invalid_argument
  static const char* kind_name(Kind kind);
};

/// Standard normal quantile (inverse CDF) for p in (0, 1): Acklam's rational
/// approximation, relative error < 1.2e-9. Deterministic (no tables, only
/// IEEE arithmetic, std::sqrt and std::log).
double standard_normal_quantile(double p);

namespace detail {
/// The tails p < 0.02425 or p > 0.97575 of standard_normal_quantile.
double normal_quantile_tail(double p);
/// The central region 0.02425 <= p <= 0.97575 (inline: the hot path).
inline double normal_quantile_central(double p) {
  const double q = p - 0.5, r = q * q;
  return (((((-3.969683028665376e+01 * r + 2.209460984245205e+02) * r - 2.759285104469687e+02) * r +
            1.383577518672690e+02) * r - 3.066479806614716e+01) * r + 2.506628277459239e+00) * q /
         (((((-5.447609879822406e+01 * r + 1.615858368580409e+02) * r - 1.556989798598866e+02) * r +
            6.680131188771972e+01) * r - 1.328068155288572e+01) * r + 1.0);
}
}  // namespace detail

/// The noise of one image row of one frame (see the header comment).
class DepthNoiseRow {
 public:
  DepthNoiseRow(const DepthNoise& noise, double fx, std::uint64_t frame_seed, int row);
  /// The reported z-depth [m] of pixel `col` whose true z-depth is z > 0 [m];
  /// 0 if the pixel drops out. With kind off, returns z unchanged.
  double apply(double z, int col) const {
    if (!on_) return z;
    const PixelNoise p = pixel(col);
    return p.dropout ? 0.0 : z + z * z * sigma_per_z2_ * p.normal;
  }

  /// The draws of pixel `col`: apply(z, col) is 0 if `dropout`, else
  /// z + z^2 * sigma_per_z2() * normal.
  struct PixelNoise {
    double normal;
    bool dropout;
  };
  PixelNoise pixel(int col) const {
    // SplitMix64: output k of the stream seeded s is mix64(s + k * golden
    // gamma) (mix64 adds the gamma once more itself).
    const std::uint64_t r = mix64(row_seed_ + static_cast<std::uint64_t>(col) * 0x9e3779b97f4a7c15ULL);
    const double u = (static_cast<double>(r >> 32) + 0.5) * 0x1.0p-32;  // in (0, 1)
    const double n = (u >= 0.02425 && u <= 1.0 - 0.02425) ? detail::normal_quantile_central(u)
                                                          : detail::normal_quantile_tail(u);
    return {n, (r & 0xFFFFFFFFULL) < dropout_threshold_};
  }
  /// sigma_disparity / (fx * baseline) [1/m]: sigma_z = z^2 * sigma_per_z2.
  double sigma_per_z2() const { return sigma_per_z2_; }

 private:
  std::uint64_t row_seed_;
  bool on_;
  double sigma_per_z2_;     // sigma_disparity / (fx * baseline) [1/m]
  std::uint64_t dropout_threshold_;  // dropout if low 32 bits < threshold (2^32 * p)
};

}  // namespace rappids
