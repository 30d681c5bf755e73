// The depth-room sampler: its end depths against a brute-force room lookup,
// its fall-backs, its parameters, and that it finds free trajectories with
// fewer candidates than fov-margin where the image is crowded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "planners/depth_room_sampler.hpp"
#include "planners/collision_checker.hpp"
#include "planners/planner.hpp"
#include "scenes/check.hpp"

namespace rappids {
namespace {

// Vertical posts ("trunks") at random columns and depths over a far wall,
// with random no-return pixels.
DepthImage crowded_image(const PinholeIntrinsics& K, std::uint64_t seed, int posts, double dropout) {
  DepthImage img(K.width, K.height);
  Rng rng(seed);
  for (auto& z : img.mm) z = 9000;
  for (int i = 0; i < posts; ++i) {
    const double depth = rng.uniform(1.2, 6.0);
    const int half = std::max(2, static_cast<int>(K.fx * 0.15 / depth));
    const int col = static_cast<int>(rng.uniform(0, K.width));
    for (int c = std::max(0, col - half); c < std::min(K.width, col + half); ++c)
      for (int r = 0; r < K.height; ++r)
        img.at(c, r) = std::min<std::uint16_t>(img.at(c, r), static_cast<std::uint16_t>(depth * 1000));
  }
  for (auto& z : img.mm)
    if (rng.uniform() < dropout) z = 0;
  return img;
}

// The nearest return in the pixel's block and the `spread` blocks around
// it, by brute force over the pixels.
double brute_room(const DepthImage& img, int block, int spread, double u, double v) {
  const int bx = std::min(static_cast<int>(u), img.width - 1) / block;
  const int by = std::min(static_cast<int>(v), img.height - 1) / block;
  double room = std::numeric_limits<double>::infinity();
  for (int r = 0; r < img.height; ++r)
    for (int c = 0; c < img.width; ++c)
      if (std::abs(r / block - by) <= spread && std::abs(c / block - bx) <= spread && img.at(c, r) != 0)
        room = std::min(room, img.depth_m(c, r));
  return room;
}

TEST(DepthRoomSampler, EndDepthsLeaveTheRoomTheImageShows) {
  const PinholeIntrinsics K;
  DepthRoomParams p;
  DepthRoomSampler s(p);
  FovSampler window(p.margin, p.ranges);
  Rng rng(11);
  int in_room = 0, fallback = 0;
  for (std::uint64_t scene = 0; scene < 6; ++scene) {
    const DepthImage img = crowded_image(K, 100 + scene, 8, 0.05);
    SamplerContext ctx;
    ctx.depth = &img;
    ctx.intrinsics = &K;
    s.begin_frame(ctx);
    window.begin_frame(ctx);
    const Eigen::Vector4d w = window.window();
    for (int i = 0; i < 400; ++i) {
      const Candidate c = s.sample(ctx, rng);
      const double d = c.pT_C.z();
      const double u = K.fx * c.pT_C.x() / d + K.cx, v = K.fy * c.pT_C.y() / d + K.cy;
      ASSERT_GE(u, w[0] - 1e-6);
      ASSERT_LE(u, w[1] + 1e-6);
      ASSERT_GE(v, w[2] - 1e-6);
      ASSERT_LE(v, w[3] + 1e-6);
      ASSERT_GE(c.T, p.ranges.T_min);
      ASSERT_LE(c.T, p.ranges.T_max);
      ASSERT_GE(d, p.ranges.d_min);
      ASSERT_LE(d, p.ranges.d_max);
      const double room = brute_room(img, p.block, p.spread, u, v);
      ASSERT_NEAR(s.room_at(u, v), room, 1e-9);
      if (room - p.clearance >= p.ranges.d_min) {
        ASSERT_LE(d, room - p.clearance + 1e-9) << "end point without the required room";
        ++in_room;
      } else {
        ++fallback;  // all max_draws pixels blocked: the last draw unchanged
      }
    }
  }
  EXPECT_GT(in_room, 1200);
  EXPECT_LT(fallback, in_room);
}

TEST(DepthRoomSampler, WithoutReturnsItIsFovMarginSampling) {
  const PinholeIntrinsics K;
  const DepthImage sky(K.width, K.height);
  SamplerContext ctx;
  ctx.depth = &sky;
  ctx.intrinsics = &K;
  DepthRoomSampler s(DepthRoomParams{});
  s.begin_frame(ctx);
  Rng rng(5);
  const EndpointRanges e;
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double d = s.sample(ctx, rng).pT_C.z();
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  const double width = e.d_max - e.d_min;
  EXPECT_NEAR(mean, 0.5 * (e.d_min + e.d_max), 3 * width / std::sqrt(12.0 * n));
  EXPECT_NEAR(var, width * width / 12, 0.03 * width * width / 12);
}

TEST(DepthRoomSampler, ABlockedHalfIsAvoidedAndAWallFallsBack) {
  const PinholeIntrinsics K;
  DepthImage img(K.width, K.height);
  for (int r = 0; r < K.height; ++r)
    for (int c = 0; c < K.width; ++c) img.at(c, r) = c < K.width / 2 ? 1000 : 8000;  // 1 m on the left
  SamplerContext ctx;
  ctx.depth = &img;
  ctx.intrinsics = &K;
  DepthRoomSampler s(DepthRoomParams{});
  s.begin_frame(ctx);
  Rng rng(7);
  int left = 0;
  for (int i = 0; i < 4000; ++i) left += s.sample(ctx, rng).pT_C.x() < 0;
  // Only all 8 draws on the left end there: 2^-8 of the samples.
  EXPECT_LE(left, 40);

  for (auto& z : img.mm) z = 1000;  // a wall at 1 m: no room anywhere
  s.begin_frame(ctx);
  for (int i = 0; i < 1000; ++i) {
    const double d = s.sample(ctx, rng).pT_C.z();
    ASSERT_GE(d, 1.5);
    ASSERT_LE(d, 4.0);
  }
}

TEST(DepthRoomSampler, ParametersAreValidatedByName) {
  const StrategyRegistry reg = make_builtin_strategy_registry();
  EXPECT_NO_THROW(reg.make_sampler("depth-room", StrategyParams{{"clearance", 0.8}, {"block", 8}, {"max_draws", 2}}));
  for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{
           {"clearance", 0.0}, {"block", 0}, {"block", 2.5}, {"max_draws", 0}, {"margin", 0.5}, {"d_min", -1}}) {
    try {
      reg.make_sampler("depth-room", StrategyParams{{key, value}});
      ADD_FAILURE() << key << " = " << value << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(reg.make_sampler("depth-room", StrategyParams{{"room", 1.0}}), std::invalid_argument);
  const PinholeIntrinsics K;
  const DepthImage small(K.width / 2, K.height / 2);
  SamplerContext ctx;
  ctx.depth = &small;
  ctx.intrinsics = &K;
  DepthRoomSampler s(DepthRoomParams{});
  EXPECT_THROW(s.begin_frame(ctx), std::invalid_argument);
}

// The parameters' validate() reports through scenes/check.hpp: "<Struct>.<field>
// <requirement>, got <value>", the value in its shortest form.
TEST(DepthRoomSampler, MessagesGiveFieldRequirementAndShortestValue) {
  auto message = [](const auto& params) {
    try {
      params.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  DepthRoomParams p;
  p.margin = 0.5;
  EXPECT_EQ(message(p), "DepthRoomParams.margin must be in [0, 0.5), got 0.5");
  p = DepthRoomParams{};
  p.clearance = -0.25;
  EXPECT_EQ(message(p), "DepthRoomParams.clearance must be finite and > 0, got -0.25");  // not -0.250000
  p = DepthRoomParams{};
  p.block = 0;
  EXPECT_EQ(message(p), "DepthRoomParams.block must be >= 1, got 0");
  EndpointRanges r;
  r.d_max = 0.5 * r.d_min;
  EXPECT_EQ(message(r), "EndpointRanges.d_max must be finite and >= d_min (" + check::number(r.d_min) + "), got " +
                            check::number(0.5 * r.d_min));
  r = EndpointRanges{};
  r.T_min = 0.0;
  EXPECT_EQ(message(r), "EndpointRanges.T_min must be finite and > 0, got 0");
  try {
    make_builtin_strategy_registry().make_sampler("depth-room", StrategyParams{{"block", 2.5}});
    ADD_FAILURE() << "block 2.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("must be an integer, got 2.5"), std::string::npos) << e.what();
  }
}

// The point of the heuristic: in a crowded image, more of its candidates are
// called collision-free by the (unchanged) pyramid checker than fov-margin's.
TEST(DepthRoomSampler, MoreOfItsCandidatesAreCollisionFree) {
  const PinholeIntrinsics K;
  const StrategyRegistry reg = make_builtin_strategy_registry();
  const char* names[2] = {"depth-room", "fov-margin"};
  long free_count[2] = {0, 0};
  const int per_scene = 300;
  for (int scene = 0; scene < 30; ++scene) {
    const DepthImage img = crowded_image(K, 500 + scene, 14, 0.0);
    SamplerContext ctx;
    ctx.depth = &img;
    ctx.intrinsics = &K;
    for (int k = 0; k < 2; ++k) {
      auto sampler = reg.make_sampler(names[k]);
      sampler->begin_frame(ctx);
      PyramidCollisionChecker checker;
      checker.reset(img, K);
      Rng rng(1000 + scene);
      for (int i = 0; i < per_scene; ++i) {
        const Candidate c = sampler->sample(ctx, rng);
        const Trajectory t(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d::Zero(), c.pT_C, c.T);
        free_count[k] += checker.is_collision_free(t);
      }
    }
  }
  const double total = 30.0 * per_scene;
  printf("free fraction: depth-room %.3f, fov-margin %.3f\n", free_count[0] / total, free_count[1] / total);
  RecordProperty("free_depth_room", static_cast<int>(free_count[0]));
  RecordProperty("free_fov_margin", static_cast<int>(free_count[1]));
  EXPECT_GT(free_count[0], 1.5 * free_count[1]);
}

}  // namespace
}  // namespace rappids
