#pragma once
// Candidate samplers: where candidate trajectories end (pT, in C) and how
// long they take (T).
#include <string>

#include <Eigen/Core>

#include "planners/strategy_registry.hpp"
#include "scenes/camera_model.hpp"
#include "scenes/random.hpp"

namespace rappids {

/// One candidate before its trajectory is built: end point in C, duration.
struct Candidate {
  Eigen::Vector3d pT_C = Eigen::Vector3d::Zero();  ///< [m]
  double T = 1.0;                                  ///< [s]
};

/// What a sampler may look at (p0 is the origin of C). Pointers stay valid
/// for the frame.
struct SamplerContext {
  const DepthImage* depth = nullptr;
  const PinholeIntrinsics* intrinsics = nullptr;
  Eigen::Vector3d v0_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d a0_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_C = Eigen::Vector3d::Zero();
};

class Sampler {
 public:
  virtual ~Sampler() = default;
  /// Called once per frame before sample() (precompute per-frame data here).
  virtual void begin_frame(const SamplerContext& ctx) = 0;
  /// Every random draw comes from rng, so a seed fixes the sequence.
  virtual Candidate sample(const SamplerContext& ctx, Rng& rng) = 0;
};

/// Ranges of the sampled end-point depth and duration.
/// Defaults for a 3 m/s forest flight: with a per-axis limit of 3 m/s and
/// flight at 2-3 m/s, a trajectory that brakes to rest covers about
/// v0 T / 2, i.e. 1.5-4.5 m in 1.5-3 s; end points deeper than 4 m rarely
/// pass the velocity check and would need pyramids deeper than the nearest
/// trees allow, shallower than 1.5 m are barely past min_check_distance.
/// (The original RAPPIDS: d in [1.5, 3] m, T in [2, 3] s.) On an open scene
/// at 2.5 m/s these defaults reach a best utility of 2.0 m/s against 1.5 m/s
/// with the original ranges; wider ones (d to 6 m, T in [1, 4] s) reach the
/// same and waste half the candidates on the velocity limit.
struct EndpointRanges {
  double d_min = 1.5;  ///< [m] end-point z-depth
  double d_max = 4.0;  ///< [m]
  double T_min = 1.5;  ///< [s] duration
  double T_max = 3.0;  ///< [s]
  /// Throws std::invalid_argument: needs 0 < d_min <= d_max, 0 < T_min <= T_max.
  void validate() const;
};

/// Pixel uniform in a window of the image, depth and duration uniform in
/// their ranges; pT = back-projection of (u, v) at that depth.
/// margin = 0: the whole image ("full-fov", the original RAPPIDS); margin =
/// 0.1: 10 % to 90 % of the horizontal and of the vertical field-of-view
/// angle ("fov-margin", the paper); pixels stay uniform inside the window.
class FovSampler : public Sampler {
 public:
  FovSampler(double margin, const EndpointRanges& ranges);
  void begin_frame(const SamplerContext& ctx) override;
  Candidate sample(const SamplerContext& ctx, Rng& rng) override;

  double margin() const { return margin_; }
  const EndpointRanges& ranges() const { return ranges_; }
  /// The pixel window of the current frame: u in [u0, u1), v in [v0, v1).
  Eigen::Vector4d window() const { return {u0_, u1_, v0_, v1_}; }

 private:
  double margin_;
  EndpointRanges ranges_;
  double u0_ = 0, u1_ = 0, v0_ = 0, v1_ = 0;
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
};

/// Reads d_min, d_max, T_min, T_max (defaults EndpointRanges) for a factory.
EndpointRanges read_endpoint_ranges(ParamReader& r);

/// Factories for the registry. Parameters: d_min, d_max [m], T_min, T_max [s]
/// (defaults EndpointRanges) and, for fov-margin, margin (default 0.1, in
/// [0, 0.5)).
std::unique_ptr<Sampler> make_full_fov_sampler(const StrategyParams& params);
std::unique_ptr<Sampler> make_fov_margin_sampler(const StrategyParams& params);

}  // namespace rappids
