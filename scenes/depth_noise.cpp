#include "scenes/depth_noise.hpp"

#include <cmath>
#include <stdexcept>

#include "scenes/random.hpp"

namespace rappids {

void DepthNoise::validate() const {
  auto bad = [](const char* f, double v) {
    throw std::invalid_argument(std::string("DepthNoise.") + f + " is invalid: " + std::to_string(v));
  };
  if (kind != Kind::kOff && kind != Kind::kStereo) bad("kind", static_cast<double>(kind));
  if (!(sigma_disparity_px >= 0.0) || !std::isfinite(sigma_disparity_px)) bad("sigma_disparity_px", sigma_disparity_px);
  if (!(baseline_m > 0.0) || !std::isfinite(baseline_m)) bad("baseline_m", baseline_m);
  if (!(dropout_probability >= 0.0 && dropout_probability <= 1.0)) bad("dropout_probability", dropout_probability);
}

double DepthNoise::sigma_z(double z, double fx) const {
  if (kind == Kind::kOff) return 0.0;
  return z * z * sigma_disparity_px / (fx * baseline_m);
}

DepthNoise::Kind DepthNoise::parse_kind(const std::string& name) {
  if (name == "off") return Kind::kOff;
  if (name == "stereo") return Kind::kStereo;
  throw std::invalid_argument("DepthNoise.kind is invalid: \"" + name + "\" (valid: off, stereo)");
}

const char* DepthNoise::kind_name(Kind kind) {
  switch (kind) {
    case Kind::kOff: return "off";
    case Kind::kStereo: return "stereo";
  }
  return "?";
}

namespace detail {
double normal_quantile_tail(double p) {
  // P. J. Acklam's algorithm (2003), tail regions.
  constexpr double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                           -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[4] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                           3.754408661907416e+00};
  const bool lower = p < 0.5;
  const double q = std::sqrt(-2.0 * (lower ? std::log(p) : std::log1p(-p)));
  const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                   ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  return lower ? x : -x;
}
}  // namespace detail

double standard_normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    if (p == 0.0) return -HUGE_VAL;
    if (p == 1.0) return HUGE_VAL;
    return std::nan("");
  }
  constexpr double p_low = 0.02425;
  if (p < p_low || p > 1.0 - p_low) return detail::normal_quantile_tail(p);
  return detail::normal_quantile_central(p);
}

DepthNoiseRow::DepthNoiseRow(const DepthNoise& noise, double fx, std::uint64_t frame_seed, int row)
    : row_seed_(derive_seed({frame_seed, purpose(SeedPurpose::kDepthNoise), static_cast<std::uint64_t>(row)})),
      on_(noise.kind == DepthNoise::Kind::kStereo),
      sigma_per_z2_(noise.sigma_disparity_px / (fx * noise.baseline_m)),
      dropout_threshold_(static_cast<std::uint64_t>(std::ldexp(noise.dropout_probability, 32))) {}

}  // namespace rappids
