// The IMU and the state estimator produce the configured statistics: white
// noise of the configured sigma (sample std within 3 %, N = 40000), a bias
// constant within an episode, drawn with the configured sigma across seeds,
// and a vibration sinusoid at the rotor frequency of the configured amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bench/sim/imu.hpp"
#include "bench/sim/state_estimator.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d std = Eigen::Vector3d::Zero();
};

Moments moments(const std::vector<Eigen::Vector3d>& xs) {
  Moments m;
  for (const auto& x : xs) m.mean += x;
  m.mean /= static_cast<double>(xs.size());
  for (const auto& x : xs) m.std += (x - m.mean).cwiseAbs2();
  m.std = (m.std / static_cast<double>(xs.size() - 1)).cwiseSqrt();
  return m;
}

TEST(Imu, WhiteNoiseHasTheConfiguredSigmaAndBiasIsConstant) {
  ImuParams p;
  p.accel_noise_sigma = 0.2;
  p.gyro_noise_sigma = 0.01;
  p.accel_bias_sigma = 0.1;
  p.gyro_bias_sigma = 0.005;
  p.accel_vibration_amplitude.setZero();
  p.gyro_vibration_amplitude.setZero();
  Imu imu(p, 123);
  const Eigen::Vector3d c(0.3, -0.2, 9.81), w(0.1, 0.0, -0.5);
  const int n = 40000;
  std::vector<Eigen::Vector3d> a, g;
  for (int k = 0; k < n; ++k) {
    const ImuSample s = imu.measure(k * 1e-3, c, w, 130.0, 1e-3);
    a.push_back(s.specific_force_B);
    g.push_back(s.angular_velocity_B);
  }
  const Moments ma = moments(a), mg = moments(g);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ma.std[i], p.accel_noise_sigma, 0.03 * p.accel_noise_sigma) << "axis " << i;
    EXPECT_NEAR(mg.std[i], p.gyro_noise_sigma, 0.03 * p.gyro_noise_sigma) << "axis " << i;
    // The mean is truth + the episode's bias (5 standard errors).
    EXPECT_NEAR(ma.mean[i], c[i] + imu.accel_bias()[i], 5.0 * p.accel_noise_sigma / std::sqrt(n));
    EXPECT_NEAR(mg.mean[i], w[i] + imu.gyro_bias()[i], 5.0 * p.gyro_noise_sigma / std::sqrt(n));
  }
  EXPECT_GT(imu.accel_bias().norm(), 0.0);
}

TEST(Imu, BiasAcrossEpisodesHasTheConfiguredSigma) {
  ImuParams p;
  p.accel_bias_sigma = 0.05;
  p.gyro_bias_sigma = 0.002;
  std::vector<Eigen::Vector3d> ba, bg;
  for (std::uint64_t s = 0; s < 4000; ++s) {
    const Imu imu(p, derive_seed({99, s, purpose(SeedPurpose::kImuNoise)}));
    ba.push_back(imu.accel_bias());
    bg.push_back(imu.gyro_bias());
  }
  const Moments ma = moments(ba), mg = moments(bg);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ma.std[i], p.accel_bias_sigma, 0.06 * p.accel_bias_sigma);
    EXPECT_NEAR(mg.std[i], p.gyro_bias_sigma, 0.06 * p.gyro_bias_sigma);
    EXPECT_NEAR(ma.mean[i], 0.0, 5.0 * p.accel_bias_sigma / std::sqrt(4000.0));
  }
}

TEST(Imu, VibrationIsASinusoidAtTheRotorFrequency) {
  ImuParams p;
  p.accel_noise_sigma = p.accel_bias_sigma = p.gyro_noise_sigma = p.gyro_bias_sigma = 0.0;
  p.accel_vibration_amplitude = {0.3, 0.4, 0.8};
  p.gyro_vibration_amplitude = {0.02, 0.03, 0.01};
  Imu imu(p, 5);
  const Eigen::Vector3d c(0.0, 0.0, 9.81), w = Eigen::Vector3d::Zero();
  const double f = 132.0, dt = 1e-3;
  double max_err = 0.0, peak = 0.0;
  for (int k = 1; k <= 5000; ++k) {
    const ImuSample s = imu.measure(k * dt, c, w, f, dt);
    const double vib = std::sin(2.0 * M_PI * f * k * dt);
    max_err = std::max(max_err, (s.specific_force_B - (c + vib * p.accel_vibration_amplitude)).norm());
    max_err = std::max(max_err, (s.angular_velocity_B - vib * p.gyro_vibration_amplitude).norm());
    peak = std::max(peak, std::abs(s.specific_force_B.z() - c.z()));
  }
  EXPECT_LT(max_err, 1e-9);
  EXPECT_NEAR(peak, 0.8, 0.01);
}

TEST(StateEstimator, NoiseHasTheConfiguredSigma) {
  StateEstimatorNoise noise;
  noise.position_sigma_m = 0.02;
  noise.velocity_sigma_m_s = 0.05;
  noise.attitude_sigma_rad = 0.01;
  noise.angular_velocity_sigma_rad_s = 0.03;
  StateEstimator est(noise, 77);
  RigidBodyState truth;
  truth.p_W = {1.0, 2.0, 3.0};
  truth.v_W = {0.5, 0.0, -0.1};
  truth.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -1.0, 0.4).normalized()));
  truth.w_B = {0.3, 0.2, 0.1};
  std::vector<Eigen::Vector3d> ep, ev, eq, ew;
  for (int k = 0; k < 20000; ++k) {
    const RigidBodyState e = est.estimate(truth);
    ep.push_back(e.p_W - truth.p_W);
    ev.push_back(e.v_W - truth.v_W);
    const Eigen::AngleAxisd aa(truth.q_WB.conjugate() * e.q_WB);  // body-frame error
    eq.push_back(aa.angle() * aa.axis());
    ew.push_back(e.w_B - truth.w_B);
  }
  const Moments mp = moments(ep), mv = moments(ev), mq = moments(eq), mw = moments(ew);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mp.std[i], noise.position_sigma_m, 0.04 * noise.position_sigma_m);
    EXPECT_NEAR(mv.std[i], noise.velocity_sigma_m_s, 0.04 * noise.velocity_sigma_m_s);
    EXPECT_NEAR(mq.std[i], noise.attitude_sigma_rad, 0.04 * noise.attitude_sigma_rad);
    EXPECT_NEAR(mw.std[i], noise.angular_velocity_sigma_rad_s, 0.04 * noise.angular_velocity_sigma_rad_s);
    EXPECT_NEAR(mp.mean[i], 0.0, 5.0 * noise.position_sigma_m / std::sqrt(20000.0));
  }
}

}  // namespace
}  // namespace rappids
