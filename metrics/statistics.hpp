#pragma once
// Small, deterministic statistics for benchmark tables: descriptive
// statistics, numpy-compatible quantiles, Wilson score intervals for rates,
// McNemar's exact test for paired binary outcomes and a seeded paired
// bootstrap for mean differences. Every function is pure; the bootstrap draws
// from an explicitly seeded rappids::Rng, so equal inputs give equal outputs
// on every platform and thread count.
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace rappids {

/// z for a two-sided 95 % normal interval (Phi^-1(0.975)).
inline constexpr double kZ95 = 1.959963984540054;

/// A closed interval [lo, hi]; both NaN when undefined (e.g. no data).
struct ConfidenceInterval {
  double lo = std::numeric_limits<double>::quiet_NaN();
  double hi = std::numeric_limits<double>::quiet_NaN();
};

/// Arithmetic mean; NaN for an empty sample. Throws std::invalid_argument on
/// a NaN value (callers filter missing values first).
double mean(std::span<const double> xs);

/// Sample standard deviation (divisor n - 1, numpy's ddof=1); NaN for n < 2.
/// Throws std::invalid_argument on a NaN value.
double stddev(std::span<const double> xs);

/// Quantile q in [0, 1] with linear interpolation between order statistics
/// (Hyndman-Fan type 7, numpy's default "linear"): h = (n - 1) q,
/// Q = x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]).
/// NaN for an empty sample. Throws std::invalid_argument for q outside
/// [0, 1] or a NaN value. Sorts a copy.
double quantile(std::span<const double> xs, double q);

/// Several quantiles of one sample (sorted once); same rules as quantile().
std::vector<double> quantiles(std::span<const double> xs, std::span<const double> qs);

/// The tail summary the reports use for latencies and counts: p50, p90,
/// p99, max and mean of a non-empty sample.
struct TailSummary {
  double p50, p90, p99, max, mean;
};
TailSummary tail_summary(std::span<const double> xs);
/// Copies a tail summary into any struct with the same five fields.
template <class Dst>
void assign_tail(Dst& dst, const TailSummary& t) {
  dst.p50 = t.p50;
  dst.p90 = t.p90;
  dst.p99 = t.p99;
  dst.max = t.max;
  dst.mean = t.mean;
}

/// Type-7 quantile of an already ascending-sorted, NaN-free sample.
double quantile_sorted(std::span<const double> sorted, double q);

/// Wilson score interval for a binomial proportion with k successes out of
/// n trials: centre (k + z^2/2) / (n + z^2), half-width
/// z / (n + z^2) sqrt(k (n - k) / n + z^2 / 4), clamped to [0, 1].
/// NaN interval for n = 0; throws std::invalid_argument for k > n or z <= 0.
ConfidenceInterval wilson_interval(std::uint64_t k, std::uint64_t n, double z = kZ95);

/// McNemar's exact test on paired binary outcomes.
struct McNemarResult {
  std::uint64_t b = 0;  ///< discordant pairs: event in A only
  std::uint64_t c = 0;  ///< discordant pairs: event in B only
  double p_value = 1.0; ///< two-sided exact p
};

/// Two-sided exact McNemar test: p = min(1, 2 P[X <= min(b, c)]) with
/// X ~ Bin(b + c, 1/2), summed in log space (stable for large b + c).
/// p = 1 when b + c = 0. Symmetric in b and c.
McNemarResult mcnemar_exact(std::uint64_t b, std::uint64_t c);

/// Options of the paired bootstrap.
struct BootstrapOptions {
  std::uint64_t resamples = 10000;  ///< B, number of bootstrap resamples (>= 1)
  double confidence = 0.95;         ///< two-sided level of the percentile interval, in (0, 1)
  std::uint64_t seed = 0;           ///< seed of the rappids::Rng drawing the resamples
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// Result of a paired bootstrap for mean(a - b).
struct BootstrapResult {
  std::uint64_t n = 0;  ///< number of pairs
  double estimate = std::numeric_limits<double>::quiet_NaN();  ///< mean(a_i - b_i)
  ConfidenceInterval ci;          ///< percentile interval (type-7 quantiles of the B resampled means)
};

/// Paired bootstrap percentile interval for the mean difference mean(a - b):
/// B times draw n pair indices with replacement (rappids::Rng(seed).below(n)),
/// take the mean of the drawn differences, and report the type-7 quantiles
/// (1 - confidence)/2 and (1 + confidence)/2 of those means. Deterministic in
/// (a, b, options). Empty input gives n = 0 and NaNs. Throws
/// std::invalid_argument when the sizes differ or a value is NaN.
BootstrapResult paired_bootstrap_mean_diff(std::span<const double> a, std::span<const double> b,
                                           const BootstrapOptions& options);

}  // namespace rappids
