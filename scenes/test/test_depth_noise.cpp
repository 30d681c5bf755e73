// The stereo noise model: empirical sigma and dropout against the formula,
// the normal quantile against the normal CDF, seeding.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "scenes/depth_camera.hpp"
#include "scenes/depth_noise.hpp"
#include "scenes/forest.hpp"

namespace rappids {
namespace {

TEST(DepthNoise, QuantileInvertsTheNormalCdf) {
  auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (double p : {1e-9, 1e-6, 1e-3, 0.01, 0.02425, 0.05, 0.2, 0.5, 0.7, 0.97575, 0.99, 0.999999}) {
    const double x = standard_normal_quantile(p);
    // The exact quantile by two Newton steps on the CDF from x.
    double x_true = x;
    for (int it = 0; it < 2; ++it)
      x_true -= (cdf(x_true) - p) / (std::exp(-0.5 * x_true * x_true) / std::sqrt(2 * M_PI));
    EXPECT_NEAR(x, x_true, 1.2e-9 * std::abs(x_true) + 1e-12) << p;  // Acklam: relative error < 1.15e-9
  }
  for (int i = 1; i < 1000; ++i) {  // symmetric and increasing
    const double p = i / 1000.0;
    EXPECT_NEAR(standard_normal_quantile(p), -standard_normal_quantile(1 - p), 1e-8);
    EXPECT_LT(standard_normal_quantile(p - 0.0005), standard_normal_quantile(p));
  }
}

struct Stats {
  double mean = 0, sd = 0, dropout = 0, within_1sd = 0;
  std::vector<double> err;  // per pixel, NaN for dropouts
};

// A camera looking straight down from `height` onto flat ground: every
// pixel's true z-depth is exactly `height`.
Stats noisy_floor(double height, const DepthNoise& noise, std::uint64_t frame_seed, int threads = 1) {
  Forest forest;
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  DepthCameraSpec spec;
  spec.noise = noise;
  spec.threads = threads;
  DepthCamera camera(spec);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // nose down
  X_WB.translation() = Eigen::Vector3d(0, 0, height + 0.1);  // the camera is 0.1 m ahead of the body
  const DepthImage img = camera.render(scene, X_WB, frame_seed);
  Stats s;
  double sum = 0, sum2 = 0;
  int n = 0, zeros = 0;
  for (auto mm : img.mm) {
    if (mm == 0) {
      ++zeros;
      s.err.push_back(std::nan(""));
      continue;
    }
    const double e = mm * 1e-3 - height;
    s.err.push_back(e);
    sum += e;
    sum2 += e * e;
    ++n;
  }
  s.mean = sum / n;
  s.sd = std::sqrt(sum2 / n - s.mean * s.mean);
  s.dropout = static_cast<double>(zeros) / img.mm.size();
  const double model = noise.sigma_z(height, spec.intrinsics.fx);
  int within = 0;
  for (double e : s.err) within += !std::isnan(e) && std::abs(e - s.mean) <= model;
  s.within_1sd = static_cast<double>(within) / n;
  return s;
}

TEST(DepthNoise, EmpiricalSigmaMatchesModel) {
  DepthNoise noise;
  noise.kind = DepthNoise::Kind::kStereo;
  const double fx = PinholeIntrinsics{}.fx;
  for (double z : {2.0, 5.0}) {
    const double model = z * z * noise.sigma_disparity_px / (fx * noise.baseline_m);
    EXPECT_DOUBLE_EQ(noise.sigma_z(z, fx), model);
    const Stats s = noisy_floor(z, noise, 1234);
    const int n = static_cast<int>(s.err.size() * (1 - s.dropout));
    EXPECT_NEAR(s.sd, model, 0.03 * model) << "z = " << z;          // within 3 %
    EXPECT_NEAR(s.mean, 0.0, 4 * model / std::sqrt(n) + 5e-4) << "z = " << z;  // unbiased (+ rounding)
    EXPECT_NEAR(s.within_1sd, 0.6827, 0.01) << "z = " << z;         // Gaussian-shaped
  }
  // The error grows like z^2: sigma(5) / sigma(2) = 6.25.
  const Stats a = noisy_floor(2.0, noise, 7), b = noisy_floor(5.0, noise, 7);
  EXPECT_NEAR(b.sd / a.sd, 6.25, 0.25);
}

TEST(DepthNoise, DropoutFractionMatches) {
  for (double p : {0.01, 0.2}) {
    DepthNoise noise;
    noise.kind = DepthNoise::Kind::kStereo;
    noise.dropout_probability = p;
    const Stats s = noisy_floor(2.0, noise, 99);
    const double n = static_cast<double>(s.err.size());
    EXPECT_NEAR(s.dropout, p, 5 * std::sqrt(p * (1 - p) / n)) << p;
  }
  DepthNoise none;
  none.kind = DepthNoise::Kind::kStereo;
  none.dropout_probability = 0.0;
  EXPECT_EQ(noisy_floor(2.0, none, 99).dropout, 0.0);
}

TEST(DepthNoise, OffIsExact) {
  DepthNoise off;  // the default
  EXPECT_EQ(off.kind, DepthNoise::Kind::kOff);
  const Stats s = noisy_floor(2.0, off, 1);
  EXPECT_EQ(s.dropout, 0.0);
  EXPECT_LT(s.sd, 1e-9);
  EXPECT_NEAR(s.mean, 0.0, 1e-9);
  EXPECT_EQ(DepthNoiseRow(off, 386.0, 1, 0).apply(2.5, 3), 2.5);
}

TEST(DepthNoise, SeededPerFrameAndPixel) {
  DepthNoise noise;
  noise.kind = DepthNoise::Kind::kStereo;
  const Stats a = noisy_floor(3.0, noise, 5), b = noisy_floor(3.0, noise, 5), c = noisy_floor(3.0, noise, 6);
  const Stats d = noisy_floor(3.0, noise, 5, 2);
  int same_ab = 0, same_ac = 0, same_ad = 0;
  for (std::size_t i = 0; i < a.err.size(); ++i) {
    auto eq = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
    same_ab += eq(a.err[i], b.err[i]);
    same_ac += eq(a.err[i], c.err[i]);
    same_ad += eq(a.err[i], d.err[i]);
  }
  EXPECT_EQ(same_ab, static_cast<int>(a.err.size()));
  EXPECT_EQ(same_ad, static_cast<int>(a.err.size()));  // thread count does not matter
  EXPECT_LT(same_ac, static_cast<int>(a.err.size()) / 10);  // another frame, other noise
  // Neighbouring pixels (along a row and along a column) are uncorrelated.
  const int w = 640;
  for (const int offset : {1, w}) {
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i + offset < a.err.size(); ++i) {
      if (std::isnan(a.err[i]) || std::isnan(a.err[i + offset])) continue;
      sxy += (a.err[i] - a.mean) * (a.err[i + offset] - a.mean);
      sxx += (a.err[i] - a.mean) * (a.err[i] - a.mean);
    }
    EXPECT_LT(std::abs(sxy / sxx), 0.01) << "offset " << offset;
  }
}

TEST(DepthNoise, ValidationAndNames) {
  auto expect_field = [](DepthNoise n, const std::string& field) {
    try {
      n.validate();
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  DepthNoise n;
  n.sigma_disparity_px = -0.1;
  expect_field(n, "sigma_disparity_px");
  n = DepthNoise{};
  n.baseline_m = std::nan("");
  expect_field(n, "baseline_m");
  n = DepthNoise{};
  n.dropout_probability = 1.5;
  expect_field(n, "dropout_probability");
  EXPECT_EQ(DepthNoise::parse_kind("stereo"), DepthNoise::Kind::kStereo);
  EXPECT_EQ(DepthNoise::parse_kind("off"), DepthNoise::Kind::kOff);
  EXPECT_STREQ(DepthNoise::kind_name(DepthNoise::Kind::kStereo), "stereo");
  EXPECT_THROW(DepthNoise::parse_kind("gaussian"), std::invalid_argument);
}

}  // namespace
}  // namespace rappids
