#include "metrics/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "scenes/check.hpp"
#include "scenes/random.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_no_nan(std::span<const double> xs, const char* what) {
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (std::isnan(xs[i])) {
      throw std::invalid_argument(std::string(what) + ": value at index " + std::to_string(i) +
                                  " is NaN");
    }
  }
}

void require_probability(double q, const char* what) {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument(std::string(what) + ": q = " + check::number(q) +
                                " is outside [0, 1]");
  }
}

// Mean of a non-empty NaN-free sample: deviations from the first value,
// summed in index order with Neumaier compensation, so that a constant
// sample has exactly its value as mean and long samples lose no digits.
double plain_mean(std::span<const double> xs) {
  const double x0 = xs.front();
  if (!std::all_of(xs.begin(), xs.end(), [](double x) { return std::isfinite(x); })) {
    double s = 0.0;  // infinities: the plain sum gives +-inf (or NaN for inf - inf)
    for (double x : xs) s += x;
    return s / static_cast<double>(xs.size());
  }
  double sum = 0.0, comp = 0.0;
  for (double x : xs) {
    const double d = x - x0;
    const double t = sum + d;
    comp += std::fabs(sum) >= std::fabs(d) ? (sum - t) + d : (d - t) + sum;
    sum = t;
  }
  return x0 + (sum + comp) / static_cast<double>(xs.size());
}

}  // namespace

double mean(std::span<const double> xs) {
  require_no_nan(xs, "mean");
  if (xs.empty()) return kNaN;
  return plain_mean(xs);
}

double stddev(std::span<const double> xs) {
  require_no_nan(xs, "stddev");
  if (xs.size() < 2) return kNaN;
  const double m = plain_mean(xs);
  double ss = 0.0;
  for (double x : xs) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(xs.size() - 1));
}

double quantile_sorted(std::span<const double> sorted, double q) {
  require_probability(q, "quantile");
  if (sorted.empty()) return kNaN;
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const double fl = std::floor(h);
  const auto i = static_cast<std::size_t>(fl);
  if (i + 1 >= sorted.size()) return sorted.back();
  const double frac = h - fl;
  const double lo = sorted[i];
  const double hi = sorted[i + 1];
  // Exact at the order statistics; no inf - inf when both neighbours agree.
  if (frac == 0.0 || lo == hi) return lo;
  return lo + frac * (hi - lo);
}

std::vector<double> quantiles(std::span<const double> xs, std::span<const double> qs) {
  require_no_nan(xs, "quantile");
  for (double q : qs) require_probability(q, "quantile");
  std::vector<double> sorted(xs.begin(), xs.end());
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> out;
  out.reserve(qs.size());
  for (double q : qs) out.push_back(quantile_sorted(sorted, q));
  return out;
}

double quantile(std::span<const double> xs, double q) {
  const double qs[] = {q};
  return quantiles(xs, qs).front();
}

ConfidenceInterval wilson_interval(std::uint64_t k, std::uint64_t n, double z) {
  if (k > n) {
    throw std::invalid_argument("wilson_interval: k = " + std::to_string(k) + " exceeds n = " +
                                std::to_string(n));
  }
  if (!(z > 0.0) || !std::isfinite(z)) {
    throw std::invalid_argument("wilson_interval: z = " + check::number(z) +
                                " must be finite and > 0");
  }
  if (n == 0) return {};
  const double kd = static_cast<double>(k);
  const double nd = static_cast<double>(n);
  const double z2 = z * z;
  const double denom = nd + z2;
  const double centre = (kd + 0.5 * z2) / denom;
  const double half = z / denom * std::sqrt(kd * (nd - kd) / nd + 0.25 * z2);
  ConfidenceInterval out{centre - half, centre + half};
  // The exact bounds at k = 0 and k = n are 0 and 1; rounding may overshoot.
  out.lo = std::clamp(k == 0 ? 0.0 : out.lo, 0.0, 1.0);
  out.hi = std::clamp(k == n ? 1.0 : out.hi, 0.0, 1.0);
  return out;
}

McNemarResult mcnemar_exact(std::uint64_t b, std::uint64_t c) {
  McNemarResult r{b, c, 1.0};
  const std::uint64_t n = b + c;
  if (n == 0) return r;
  const std::uint64_t k = std::min(b, c);
  // P[X <= k] = 2^-n sum_{i<=k} C(n, i). For k <= n / 2 the terms grow with
  // i, so factor out the largest, C(n, k): the remaining ratios
  // C(n, i) / C(n, k) lie in (0, 1] and follow from
  // C(n, i - 1) = C(n, i) i / (n - i + 1). No overflow, no allocation.
  double log_binom_k = 0.0;
  for (std::uint64_t i = 1; i <= k; ++i) {
    log_binom_k += std::log(static_cast<double>(n - i + 1)) - std::log(static_cast<double>(i));
  }
  double s = 1.0;
  double ratio = 1.0;
  for (std::uint64_t i = k; i >= 1; --i) {
    ratio *= static_cast<double>(i) / static_cast<double>(n - i + 1);
    s += ratio;
    if (ratio < s * 0x1p-60) break;  // the remaining (smaller) terms cannot change s
  }
  const double pivot = log_binom_k;
  const double log_tail = pivot + std::log(s) - static_cast<double>(n) * std::log(2.0);
  r.p_value = std::min(1.0, 2.0 * std::exp(log_tail));
  return r;
}

void BootstrapOptions::validate() const {
  check::at_least("BootstrapOptions.resamples", resamples, 1);
  check::require(confidence > 0.0 && confidence < 1.0, "BootstrapOptions.confidence", "must be in (0, 1)", confidence);
}

BootstrapResult paired_bootstrap_mean_diff(std::span<const double> a, std::span<const double> b,
                                           const BootstrapOptions& options) {
  options.validate();
  if (a.size() != b.size()) {
    throw std::invalid_argument("paired_bootstrap_mean_diff: sample sizes differ (" +
                                std::to_string(a.size()) + " vs " + std::to_string(b.size()) + ")");
  }
  require_no_nan(a, "paired_bootstrap_mean_diff (a)");
  require_no_nan(b, "paired_bootstrap_mean_diff (b)");
  BootstrapResult r;
  r.n = a.size();
  if (a.empty()) return r;
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  r.estimate = plain_mean(d);

  Rng rng(options.seed);
  const std::uint64_t n = d.size();
  std::vector<double> means(options.resamples);
  for (auto& m : means) {
    double s = 0.0;
    for (std::uint64_t j = 0; j < n; ++j) s += d[rng.below(n)];
    m = s / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  const double alpha = 1.0 - options.confidence;
  r.ci.lo = quantile_sorted(means, 0.5 * alpha);
  r.ci.hi = quantile_sorted(means, 1.0 - 0.5 * alpha);
  return r;
}

TailSummary tail_summary(std::span<const double> xs) {
  const double qs[] = {0.5, 0.9, 0.99, 1.0};
  const auto q = quantiles(xs, qs);
  return {q[0], q[1], q[2], q[3], mean(xs)};
}

}  // namespace rappids
