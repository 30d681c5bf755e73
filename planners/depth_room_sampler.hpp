#pragma once
// "depth-room": a depth-aware sampler, the worked example of README's
// "Adding a heuristic" (none of the RAPPIDS papers has it).
//
// The FOV samplers draw end points blindly: in a dense forest most of them
// lie behind a trunk and the collision checker rejects them one by one. This
// sampler draws the pixel as fov-margin does, then looks at the depth image
// around it: the nearest return in the pixel's block of `block` x `block`
// pixels is the room in that direction, and the end depth is drawn uniform in
// [d_min, min(d_max, room - clearance)]. Where there is no such room (a trunk
// closer than d_min + clearance) the pixel is redrawn, at most `max_draws`
// times; the last draw is then returned unchanged (the checker decides).
// No-return pixels (0) carry no information and do not limit the room.
//
// Every candidate still goes through the full collision check: this only
// changes where candidates are drawn, not what is called free.
#include <cstdint>
#include <memory>
#include <vector>

#include "planners/sampler.hpp"

namespace rappids {

struct DepthRoomParams {
  double margin = 0.1;       ///< FOV margin as fov-margin's, in [0, 0.5)
  EndpointRanges ranges;     ///< end depth and duration ranges
  double clearance = 0.6;    ///< [m] free depth required beyond the end point (> 0; the planning radius)
  int block = 16;            ///< [px] side of the blocks whose nearest return is the room (>= 1)
  int max_draws = 8;         ///< pixel draws per candidate (>= 1)
  int spread = 2;            ///< the room is the nearest return within this many blocks around the pixel's (>= 0)
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

class DepthRoomSampler : public Sampler {
 public:
  explicit DepthRoomSampler(const DepthRoomParams& params);
  void begin_frame(const SamplerContext& ctx) override;
  Candidate sample(const SamplerContext& ctx, Rng& rng) override;

  const DepthRoomParams& params() const { return params_; }
  /// The room [m] at pixel (u, v) of the current frame: the nearest return in
  /// its block, +inf if the block has none.
  double room_at(double u, double v) const;

 private:
  DepthRoomParams params_;
  FovSampler window_;                 ///< pixel window and back-projection
  int blocks_x_ = 0, blocks_y_ = 0;
  std::vector<std::uint16_t> block_min_mm_;  ///< 0 = no return in the block
  double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
  double u0_ = 0, u1_ = 0, v0_ = 0, v1_ = 0;
};

/// Registry factory. Parameters: margin, d_min, d_max, T_min, T_max (as
/// fov-margin), clearance [m], block [px], max_draws (integers given as numbers).
std::unique_ptr<Sampler> make_depth_room_sampler(const StrategyParams& params);

}  // namespace rappids
