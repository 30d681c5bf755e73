#include "planners/depth_room_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"

namespace rappids {

namespace {
int read_int(ParamReader& r, const std::string& key, int fallback) {
  const double x = r.get(key, fallback);
  if (!(std::isfinite(x) && x == std::floor(x) && std::abs(x) < 1e9))
    throw std::invalid_argument("strategy 'depth-room': parameter '" + key + "' must be an integer, got " +
                                check::number(x));
  return static_cast<int>(x);
}
}  // namespace

void DepthRoomParams::validate() const {
  check::require(margin >= 0.0 && margin < 0.5, "DepthRoomParams.margin", "must be in [0, 0.5)", margin);
  ranges.validate();
  check::positive("DepthRoomParams.clearance", clearance);
  check::at_least("DepthRoomParams.block", block, 1);
  check::at_least("DepthRoomParams.max_draws", max_draws, 1);
  check::at_least("DepthRoomParams.spread", spread, 0);
}

namespace {
const DepthRoomParams& validated(const DepthRoomParams& p) {
  p.validate();
  return p;
}
}  // namespace

DepthRoomSampler::DepthRoomSampler(const DepthRoomParams& params)
    : params_(validated(params)), window_(params_.margin, params_.ranges) {}

void DepthRoomSampler::begin_frame(const SamplerContext& ctx) {
  window_.begin_frame(ctx);
  if (ctx.depth == nullptr) throw std::invalid_argument("DepthRoomSampler: SamplerContext.depth is null");
  const DepthImage& img = *ctx.depth;
  const PinholeIntrinsics& K = *ctx.intrinsics;
  if (img.width != K.width || img.height != K.height)
    throw std::invalid_argument("DepthRoomSampler: depth image " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " does not match the intrinsics " +
                                std::to_string(K.width) + "x" + std::to_string(K.height));
  fx_ = K.fx;
  fy_ = K.fy;
  cx_ = K.cx;
  cy_ = K.cy;
  const Eigen::Vector4d w = window_.window();
  u0_ = w[0];
  u1_ = w[1];
  v0_ = w[2];
  v1_ = w[3];
  const int b = params_.block;
  blocks_x_ = (img.width + b - 1) / b;
  blocks_y_ = (img.height + b - 1) / b;
  block_min_mm_.assign(static_cast<std::size_t>(blocks_x_) * blocks_y_, 0);
  for (int row = 0; row < img.height; ++row) {
    std::uint16_t* mins = &block_min_mm_[static_cast<std::size_t>(row / b) * blocks_x_];
    const std::uint16_t* px = &img.mm[static_cast<std::size_t>(row) * img.width];
    for (int col = 0; col < img.width; ++col) {
      const std::uint16_t z = px[col];
      std::uint16_t& m = mins[col / b];
      if (z != 0 && (m == 0 || z < m)) m = z;
    }
  }
  // Widen each block's room to its neighbours' within `spread` blocks, so
  // that the room also covers the vehicle's width around the end point.
  const int s = params_.spread;
  if (s > 0) {
    const std::vector<std::uint16_t> own = block_min_mm_;
    for (int by = 0; by < blocks_y_; ++by)
      for (int bx = 0; bx < blocks_x_; ++bx) {
        std::uint16_t m = 0;
        for (int y = std::max(0, by - s); y <= std::min(blocks_y_ - 1, by + s); ++y)
          for (int x = std::max(0, bx - s); x <= std::min(blocks_x_ - 1, bx + s); ++x) {
            const std::uint16_t z = own[static_cast<std::size_t>(y) * blocks_x_ + x];
            if (z != 0 && (m == 0 || z < m)) m = z;
          }
        block_min_mm_[static_cast<std::size_t>(by) * blocks_x_ + bx] = m;
      }
  }
}

double DepthRoomSampler::room_at(double u, double v) const {
  const int bx = std::clamp(static_cast<int>(u) / params_.block, 0, blocks_x_ - 1);
  const int by = std::clamp(static_cast<int>(v) / params_.block, 0, blocks_y_ - 1);
  const std::uint16_t m = block_min_mm_[static_cast<std::size_t>(by) * blocks_x_ + bx];
  return m == 0 ? std::numeric_limits<double>::infinity() : 1e-3 * m;
}

Candidate DepthRoomSampler::sample(const SamplerContext& /*ctx*/, Rng& rng) {
  const EndpointRanges& e = params_.ranges;
  double u = 0, v = 0, d = 0;
  for (int draw = 0; draw < params_.max_draws; ++draw) {
    u = rng.uniform(u0_, u1_);
    v = rng.uniform(v0_, v1_);
    const double limit = std::min(e.d_max, room_at(u, v) - params_.clearance);
    if (limit >= e.d_min) {
      d = rng.uniform(e.d_min, limit);
      break;
    }
    d = rng.uniform(e.d_min, e.d_max);  // no room here: kept only if it is the last draw
  }
  Candidate c;
  c.T = rng.uniform(e.T_min, e.T_max);
  c.pT_C = Eigen::Vector3d(d * (u - cx_) / fx_, d * (v - cy_) / fy_, d);
  return c;
}

std::unique_ptr<Sampler> make_depth_room_sampler(const StrategyParams& params) {
  ParamReader r(params, "depth-room");
  DepthRoomParams p;
  p.margin = r.get("margin", p.margin);
  p.ranges = read_endpoint_ranges(r);
  p.clearance = r.get("clearance", p.clearance);
  p.block = read_int(r, "block", p.block);
  p.max_draws = read_int(r, "max_draws", p.max_draws);
  p.spread = read_int(r, "spread", p.spread);
  r.finish();
  return std::make_unique<DepthRoomSampler>(p);
}

}  // namespace rappids
