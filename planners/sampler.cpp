#include "planners/sampler.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace rappids {

void EndpointRanges::validate() const {
  check::positive("EndpointRanges.d_min", d_min);
  check::require(std::isfinite(d_max) && d_max >= d_min, "EndpointRanges.d_max",
                 "must be finite and >= d_min (" + check::number(d_min) + ")", d_max);
  check::positive("EndpointRanges.T_min", T_min);
  check::require(std::isfinite(T_max) && T_max >= T_min, "EndpointRanges.T_max",
                 "must be finite and >= T_min (" + check::number(T_min) + ")", T_max);
}

FovSampler::FovSampler(double margin, const EndpointRanges& ranges) : margin_(margin), ranges_(ranges) {
  check::require(margin >= 0.0 && margin < 0.5, "FovSampler.margin", "must be in [0, 0.5)", margin);
  ranges_.validate();
}

void FovSampler::begin_frame(const SamplerContext& ctx) {
  if (ctx.intrinsics == nullptr) throw std::invalid_argument("FovSampler: SamplerContext.intrinsics is null");
  const PinholeIntrinsics& K = *ctx.intrinsics;
  fx_ = K.fx;
  fy_ = K.fy;
  cx_ = K.cx;
  cy_ = K.cy;
  // The window spans margin..1-margin of the field-of-view angle.
  auto window = [this](double size, double f, double c, double& lo, double& hi) {
    const double th0 = std::atan((0.0 - c) / f), th1 = std::atan((size - c) / f);
    const double span = th1 - th0;
    lo = margin_ == 0.0 ? 0.0 : c + f * std::tan(th0 + margin_ * span);
    hi = margin_ == 0.0 ? size : c + f * std::tan(th1 - margin_ * span);
  };
  window(K.width, K.fx, K.cx, u0_, u1_);
  window(K.height, K.fy, K.cy, v0_, v1_);
}

Candidate FovSampler::sample(const SamplerContext& /*ctx*/, Rng& rng) {
  const double u = rng.uniform(u0_, u1_);
  const double v = rng.uniform(v0_, v1_);
  const double d = rng.uniform(ranges_.d_min, ranges_.d_max);
  Candidate c;
  c.T = rng.uniform(ranges_.T_min, ranges_.T_max);
  c.pT_C = Eigen::Vector3d(d * (u - cx_) / fx_, d * (v - cy_) / fy_, d);
  return c;
}

EndpointRanges read_endpoint_ranges(ParamReader& r) {
  EndpointRanges e;
  e.d_min = r.get("d_min", e.d_min);
  e.d_max = r.get("d_max", e.d_max);
  e.T_min = r.get("T_min", e.T_min);
  e.T_max = r.get("T_max", e.T_max);
  return e;
}

std::unique_ptr<Sampler> make_full_fov_sampler(const StrategyParams& params) {
  ParamReader r(params, "full-fov");
  const EndpointRanges e = read_endpoint_ranges(r);
  r.finish();
  return std::make_unique<FovSampler>(0.0, e);
}

std::unique_ptr<Sampler> make_fov_margin_sampler(const StrategyParams& params) {
  ParamReader r(params, "fov-margin");
  const EndpointRanges e = read_endpoint_ranges(r);
  const double margin = r.get("margin", 0.1);
  r.finish();
  return std::make_unique<FovSampler>(margin, e);
}

}  // namespace rappids
