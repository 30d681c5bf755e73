#pragma once
// "goal-window": a sampler that draws candidate end pixels in a window around
// the goal's image instead of over the whole field of view. Not part of
// rappids-bench: it lives outside the library and reaches it only through the
// installed headers (planners/sampler.hpp) and rappids::harness.
//
// Per frame, the goal G (in C) is projected into the image; if it lies behind
// the camera the window is the whole image. Otherwise the window is centred
// on the projection clamped into the image, `half_width` of the image width
// (height) to each side, clipped to the image. The pixel is uniform in the
// window, the end depth and duration uniform in their ranges (as fov-margin).
#include <memory>

#include "planners/sampler.hpp"
#include "planners/strategy_registry.hpp"

namespace example {

struct GoalWindowParams {
  double half_width = 0.25;        ///< window half-size, fraction of the image size, in (0, 0.5]
  rappids::EndpointRanges ranges;  ///< end depth and duration ranges (fov-margin's defaults)
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

class GoalWindowSampler : public rappids::Sampler {
 public:
  explicit GoalWindowSampler(const GoalWindowParams& params);
  void begin_frame(const rappids::SamplerContext& ctx) override;
  rappids::Candidate sample(const rappids::SamplerContext& ctx, rappids::Rng& rng) override;

 private:
  GoalWindowParams params_;
  rappids::PinholeIntrinsics k_;
  double u0_ = 0, u1_ = 0, v0_ = 0, v1_ = 0;  ///< the current window [px]
};

/// Registry factory. Parameters: half_width, d_min, d_max [m], T_min, T_max [s].
std::unique_ptr<rappids::Sampler> make_goal_window_sampler(const rappids::StrategyParams& params);

}  // namespace example
