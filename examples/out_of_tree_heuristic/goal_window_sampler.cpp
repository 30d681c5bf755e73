#include "goal_window_sampler.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace example {

void GoalWindowParams::validate() const {
  rappids::check::require(half_width > 0.0 && half_width <= 0.5, "GoalWindowParams.half_width", "must be in (0, 0.5]",
                          half_width);
  ranges.validate();
}

GoalWindowSampler::GoalWindowSampler(const GoalWindowParams& params) : params_(params) { params_.validate(); }

void GoalWindowSampler::begin_frame(const rappids::SamplerContext& ctx) {
  if (ctx.intrinsics == nullptr) throw std::invalid_argument("goal-window: SamplerContext.intrinsics is null");
  k_ = *ctx.intrinsics;
  const double w = k_.width, h = k_.height;
  if (!(ctx.goal_C.z() > 0.0)) {  // the goal is behind the camera: the whole image
    u0_ = 0.0, u1_ = w, v0_ = 0.0, v1_ = h;
    return;
  }
  const Eigen::Vector2d g = k_.project(ctx.goal_C);
  const double uc = std::clamp(g.x(), 0.0, w), vc = std::clamp(g.y(), 0.0, h);
  u0_ = std::max(0.0, uc - params_.half_width * w);
  u1_ = std::min(w, uc + params_.half_width * w);
  v0_ = std::max(0.0, vc - params_.half_width * h);
  v1_ = std::min(h, vc + params_.half_width * h);
}

rappids::Candidate GoalWindowSampler::sample(const rappids::SamplerContext& /*ctx*/, rappids::Rng& rng) {
  const double u = rng.uniform(u0_, u1_);
  const double v = rng.uniform(v0_, v1_);
  const double d = rng.uniform(params_.ranges.d_min, params_.ranges.d_max);
  rappids::Candidate c;
  c.T = rng.uniform(params_.ranges.T_min, params_.ranges.T_max);
  c.pT_C = k_.back_project(u, v, d);
  return c;
}

std::unique_ptr<rappids::Sampler> make_goal_window_sampler(const rappids::StrategyParams& params) {
  rappids::ParamReader r(params, "goal-window");
  GoalWindowParams p;
  p.half_width = r.get("half_width", p.half_width);
  p.ranges = rappids::read_endpoint_ranges(r);
  r.finish();
  return std::make_unique<GoalWindowSampler>(p);
}

}  // namespace example
