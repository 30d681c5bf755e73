// Statistics against known values, brute force and invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "metrics/statistics.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- Wilson ------------------------------------------------------------------

TEST(Wilson, KnownValues) {
  // Reference values: Wilson (1927) score interval, z = 1.96, as tabulated
  // by e.g. Newcombe (1998) and statsmodels' proportion_confint(method="wilson").
  struct Case { std::uint64_t k, n; double lo, hi; };
  for (const Case& c : {Case{0, 10, 0.0, 0.2775}, Case{5, 10, 0.2366, 0.7634}, Case{81, 263, 0.2553, 0.3662},
                        Case{10, 10, 0.7225, 1.0}}) {
    const ConfidenceInterval i = wilson_interval(c.k, c.n);
    EXPECT_NEAR(i.lo, c.lo, 1e-4) << c.k << "/" << c.n;
    EXPECT_NEAR(i.hi, c.hi, 1e-4) << c.k << "/" << c.n;
  }
}

TEST(Wilson, InvariantsAndEdges) {
  for (std::uint64_t n : {1u, 2u, 7u, 50u, 1000u}) {
    for (std::uint64_t k = 0; k <= n; k += (n > 50 ? 37 : 1)) {
      const ConfidenceInterval i = wilson_interval(k, n);
      const double p = static_cast<double>(k) / static_cast<double>(n);
      EXPECT_LE(0.0, i.lo);
      EXPECT_LE(i.lo, p);
      EXPECT_LE(p, i.hi);
      EXPECT_LE(i.hi, 1.0);
      // Symmetry: the interval of n - k is the mirror image.
      const ConfidenceInterval m = wilson_interval(n - k, n);
      EXPECT_NEAR(i.lo, 1.0 - m.hi, 1e-12);
      EXPECT_NEAR(i.hi, 1.0 - m.lo, 1e-12);
    }
  }
  const ConfidenceInterval none = wilson_interval(0, 0);
  EXPECT_TRUE(std::isnan(none.lo) && std::isnan(none.hi));
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilson_interval(1, 2, 0.0), std::invalid_argument);
  // A wider z gives a wider interval.
  EXPECT_LT(wilson_interval(3, 10, 3.0).lo, wilson_interval(3, 10).lo);
}

// ---- McNemar -----------------------------------------------------------------

TEST(McNemar, KnownValues) {
  EXPECT_NEAR(mcnemar_exact(1, 9).p_value, 0.02148, 1e-5);
  EXPECT_NEAR(mcnemar_exact(1, 9).p_value, 22.0 / 1024.0, 1e-15);
  EXPECT_DOUBLE_EQ(mcnemar_exact(5, 5).p_value, 1.0);
  EXPECT_NEAR(mcnemar_exact(0, 7).p_value, 0.015625, 1e-15);
  EXPECT_DOUBLE_EQ(mcnemar_exact(0, 0).p_value, 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact(0, 1).p_value, 1.0);
  EXPECT_EQ(mcnemar_exact(3, 8).b, 3u);
  EXPECT_EQ(mcnemar_exact(3, 8).c, 8u);
}

// Exact reference: integer binomial coefficients, summed in long double.
double brute_force_mcnemar(std::uint64_t b, std::uint64_t c) {
  const std::uint64_t n = b + c, k = std::min(b, c);
  long double tail = 0.0L;
  std::uint64_t binom = 1;  // C(n, i), exact for n <= 60
  for (std::uint64_t i = 0; i <= k; ++i) {
    if (i > 0) binom = binom * (n - i + 1) / i;
    tail += static_cast<long double>(binom);
  }
  const long double p = 2.0L * tail / std::ldexp(1.0L, static_cast<int>(n));
  return static_cast<double>(std::min(1.0L, p));
}

TEST(McNemar, MatchesBruteForceAndIsSymmetric) {
  for (std::uint64_t b = 0; b <= 30; ++b) {
    for (std::uint64_t c = 0; c <= 30; ++c) {
      const double p = mcnemar_exact(b, c).p_value;
      EXPECT_EQ(p, mcnemar_exact(c, b).p_value) << b << "," << c;
      if (b + c == 0) continue;
      EXPECT_NEAR(p, brute_force_mcnemar(b, c), 1e-12 * brute_force_mcnemar(b, c)) << b << "," << c;
    }
  }
}

TEST(McNemar, StableForLargeCounts) {
  // References computed with exact rational arithmetic (Python fractions,
  // sum of math.comb), independent of this implementation.
  EXPECT_NEAR(mcnemar_exact(400, 600).p_value / 2.7284641560660184e-10, 1.0, 1e-9);
  EXPECT_NEAR(mcnemar_exact(10, 30).p_value / 0.0022214337732293643, 1.0, 1e-9);
  EXPECT_NEAR(mcnemar_exact(2500, 2600).p_value / 0.16565587842846058, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(mcnemar_exact(100000, 100000).p_value, 1.0);
  const double tiny = mcnemar_exact(0, 3000).p_value;  // 2^-2999 underflows
  EXPECT_TRUE(tiny >= 0.0 && tiny < 1e-300);
  // p decreases as the discordance grows.
  double last = 1.0;
  for (std::uint64_t c = 100; c <= 200; c += 10) {
    const double p = mcnemar_exact(100, c).p_value;
    EXPECT_LE(p, last);
    last = p;
  }
}

// ---- Descriptive statistics and quantiles ------------------------------------

TEST(Descriptive, MeanAndStddev) {
  const std::vector<double> x = {2, 4, 4, 4, 5, 5, 7, 9};
  EXPECT_DOUBLE_EQ(mean(x), 5.0);
  EXPECT_NEAR(stddev(x), std::sqrt(32.0 / 7.0), 1e-14);  // ddof = 1
  EXPECT_TRUE(std::isnan(mean(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(stddev(std::vector<double>{1.0})));
  EXPECT_DOUBLE_EQ(stddev(std::vector<double>{3.0, 3.0, 3.0}), 0.0);
  EXPECT_THROW(mean(std::vector<double>{1.0, kNaN}), std::invalid_argument);
}

TEST(Descriptive, ConstantSamplesAreExactAndLongSumsAccurate) {
  const std::vector<double> c(12, 30.4);
  EXPECT_EQ(mean(c), 30.4);  // a naive sum gives 30.399999999999995
  EXPECT_EQ(stddev(c), 0.0);
  std::vector<double> tenths(1000000, 0.1);
  EXPECT_NEAR(mean(tenths), 0.1, 1e-17);
  // Alternating large offsets cancel exactly.
  std::vector<double> x;
  for (int i = 0; i < 1001; ++i) x.push_back(i % 2 ? 1e8 + 0.5 : 1e8 - 0.5);
  EXPECT_NEAR(mean(x), 1e8 - 0.5 / 1001.0, 1e-8);
  EXPECT_EQ(mean(std::vector<double>{1.0, std::numeric_limits<double>::infinity()}),
            std::numeric_limits<double>::infinity());
}

TEST(Quantile, NumpyType7ByHand) {
  // numpy.quantile(x, q) (method="linear"): h = (n - 1) q.
  const std::vector<double> a = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(quantile(a, 0.5), 2.5);    // h = 1.5
  EXPECT_DOUBLE_EQ(quantile(a, 0.25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(quantile(a, 0.9), 3.7);    // h = 2.7
  EXPECT_DOUBLE_EQ(quantile(a, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(a, 1.0), 4.0);
  const std::vector<double> b = {3, 1, 4, 1, 5};  // unsorted; sorted 1 1 3 4 5
  EXPECT_DOUBLE_EQ(quantile(b, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile(b, 0.1), 1.0);   // h = 0.4 between 1 and 1
  EXPECT_DOUBLE_EQ(quantile(b, 0.3), 1.4);   // h = 1.2: 1 + 0.2 (3 - 1)
  EXPECT_DOUBLE_EQ(quantile(b, 0.75), 4.0);  // h = 3
  EXPECT_DOUBLE_EQ(quantile(b, 0.99), 4.96); // h = 3.96: 4 + 0.96 (5 - 4)
  EXPECT_DOUBLE_EQ(quantile(std::vector<double>{7.5}, 0.37), 7.5);
  EXPECT_TRUE(std::isnan(quantile(std::vector<double>{}, 0.5)));
  const std::vector<double> qs = {0.25, 0.5, 0.9};
  const auto many = quantiles(a, qs);
  ASSERT_EQ(many.size(), 3u);
  EXPECT_DOUBLE_EQ(many[0], 1.75);
  EXPECT_DOUBLE_EQ(many[1], 2.5);
  EXPECT_DOUBLE_EQ(many[2], 3.7);
  EXPECT_THROW(quantile(a, 1.5), std::invalid_argument);
  EXPECT_THROW(quantile(a, -0.1), std::invalid_argument);
  EXPECT_THROW(quantile(std::vector<double>{1.0, kNaN}, 0.5), std::invalid_argument);
}

TEST(Quantile, MatchesOrderStatisticsOnRandomData) {
  Rng rng(7);
  std::vector<double> x(101);
  for (auto& v : x) v = rng.normal();
  std::vector<double> s = x;
  std::sort(s.begin(), s.end());
  // q = i / 100 is not exact in binary, so h = 100 q lands within rounding of i.
  for (int i = 0; i <= 100; ++i) EXPECT_NEAR(quantile(x, i / 100.0), s[static_cast<std::size_t>(i)], 1e-12) << i;
  for (int i = 0; i <= 100; i += 25) EXPECT_EQ(quantile(x, i / 100.0), s[static_cast<std::size_t>(i)]) << i;
  // Monotone in q.
  double last = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 1000; ++i) {
    const double v = quantile(x, i / 1000.0);
    EXPECT_LE(last, v);
    last = v;
  }
}

// ---- Paired bootstrap --------------------------------------------------------

TEST(Bootstrap, SameSeedSameIntervalOtherSeedDiffers) {
  Rng rng(11);
  std::vector<double> a(40), b(40);
  for (std::size_t i = 0; i < a.size(); ++i) {
    b[i] = rng.normal(10.0, 2.0);
    a[i] = b[i] + rng.normal(0.3, 1.0);
  }
  BootstrapOptions o;
  o.resamples = 2000;
  o.seed = 123;
  const auto r1 = paired_bootstrap_mean_diff(a, b, o);
  const auto r2 = paired_bootstrap_mean_diff(a, b, o);
  EXPECT_EQ(r1.ci.lo, r2.ci.lo);
  EXPECT_EQ(r1.ci.hi, r2.ci.hi);
  EXPECT_EQ(r1.estimate, r2.estimate);
  EXPECT_EQ(r1.n, 40u);
  o.seed = 124;
  const auto r3 = paired_bootstrap_mean_diff(a, b, o);
  EXPECT_TRUE(r3.ci.lo != r1.ci.lo || r3.ci.hi != r1.ci.hi);
  EXPECT_EQ(r3.estimate, r1.estimate);
  // ... but only slightly: both are estimates of the same interval.
  EXPECT_NEAR(r3.ci.lo, r1.ci.lo, 0.1 * (r1.ci.hi - r1.ci.lo));
  EXPECT_NEAR(r3.ci.hi, r1.ci.hi, 0.1 * (r1.ci.hi - r1.ci.lo));
  EXPECT_LE(r1.ci.lo, r1.estimate);
  EXPECT_LE(r1.estimate, r1.ci.hi);
}

TEST(Bootstrap, ContainsTrueShiftWithNormalTheoryWidth) {
  // d_i = 0.5 + e_i with the e_i in +- pairs, so the sample mean difference
  // is exactly the true shift; the interval must contain it and have about
  // the normal-theory width 2 z sd / sqrt(n).
  Rng rng(5);
  const std::size_t half = 150;
  std::vector<double> a, b;
  for (std::size_t i = 0; i < half; ++i) {
    const double base1 = rng.normal(3.0, 1.0), base2 = rng.normal(3.0, 1.0);
    const double e = rng.normal(0.0, 0.2);
    b.push_back(base1);
    a.push_back(base1 + (0.5 + e));
    b.push_back(base2);
    a.push_back(base2 + (0.5 - e));
  }
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  BootstrapOptions o;
  o.resamples = 4000;
  o.seed = 99;
  const auto r = paired_bootstrap_mean_diff(a, b, o);
  EXPECT_NEAR(r.estimate, 0.5, 1e-12);
  EXPECT_LT(r.ci.lo, 0.5);
  EXPECT_GT(r.ci.hi, 0.5);
  const double expected_width = 2.0 * kZ95 * stddev(d) / std::sqrt(static_cast<double>(d.size()));
  EXPECT_NEAR(r.ci.hi - r.ci.lo, expected_width, 0.15 * expected_width);
  // The shift is far outside the no-difference value.
  EXPECT_GT(r.ci.lo, 0.4);
}

TEST(Bootstrap, CoverageOverManyDataSets) {
  // 95 % percentile intervals for n = 30 normal differences cover the true
  // mean in roughly 93-95 % of data sets.
  Rng data(2024);
  int covered = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> a(30), b(30, 0.0);
    for (auto& v : a) v = data.normal(1.0, 1.0);
    BootstrapOptions o;
    o.resamples = 1000;
    o.seed = static_cast<std::uint64_t>(t);
    const auto r = paired_bootstrap_mean_diff(a, b, o);
    if (r.ci.lo <= 1.0 && 1.0 <= r.ci.hi) ++covered;
  }
  EXPECT_GE(covered, 174);  // 87 %
  EXPECT_LE(covered, 198);  // 99 %
}

TEST(Bootstrap, EdgesAndErrors) {
  BootstrapOptions o;
  o.resamples = 100;
  const std::vector<double> c = {2.0, 2.0, 2.0}, z = {0.5, 0.5, 0.5};
  const auto r = paired_bootstrap_mean_diff(c, z, o);
  EXPECT_EQ(r.ci.lo, 1.5);
  EXPECT_EQ(r.ci.hi, 1.5);
  const auto empty = paired_bootstrap_mean_diff(std::vector<double>{}, std::vector<double>{}, o);
  EXPECT_EQ(empty.n, 0u);
  EXPECT_TRUE(std::isnan(empty.estimate) && std::isnan(empty.ci.lo) && std::isnan(empty.ci.hi));
  EXPECT_THROW(paired_bootstrap_mean_diff(c, std::vector<double>{1.0}, o), std::invalid_argument);
  EXPECT_THROW(paired_bootstrap_mean_diff(c, std::vector<double>{1.0, kNaN, 2.0}, o), std::invalid_argument);
  BootstrapOptions bad = o;
  bad.resamples = 0;
  EXPECT_THROW(paired_bootstrap_mean_diff(c, z, bad), std::invalid_argument);
  bad = o;
  bad.confidence = 1.0;
  try {
    paired_bootstrap_mean_diff(c, z, bad);
    ADD_FAILURE() << "confidence = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("confidence"), std::string::npos);
  }
}

}  // namespace
}  // namespace rappids
