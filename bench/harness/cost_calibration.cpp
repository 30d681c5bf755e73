#include "bench/harness/cost_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bench/harness/nnls.hpp"
#include "bench/harness/provenance.hpp"

namespace rappids {
namespace {

// Linear-interpolated quantile of sorted values.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return std::nan("");
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

}  // namespace

void write_cost_samples_csv(const std::string& path, const std::vector<CostSample>& samples) {
  std::ostringstream out;
  out.precision(17);
  out << "cpu_s";
  for (int k = 0; k < kNumCostKinds; ++k) out << ',' << to_string(cost_kind(k));
  out << '\n';
  for (const CostSample& s : samples) {
    out << s.cpu_s;
    for (const std::uint64_t n : s.counts.n) out << ',' << n;
    out << '\n';
  }
  write_text_file_atomic(path, out.str());
}

PlatformProfile fit_profile(const std::vector<CostSample>& samples, const std::string& name,
                            const std::string& provenance) {
  std::vector<const CostSample*> rows;
  for (const CostSample& s : samples)
    if (s.cpu_s > 0 && std::isfinite(s.cpu_s)) rows.push_back(&s);
  if (rows.empty()) throw std::invalid_argument("fit_profile: no frame with a measured time");
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), kNumCostKinds);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int k = 0; k < kNumCostKinds; ++k)
      A(static_cast<Eigen::Index>(r), k) = static_cast<double>(rows[r]->counts.n[static_cast<std::size_t>(k)]) / rows[r]->cpu_s;
  const Eigen::VectorXd x = nnls(A, b);
  PlatformProfile p;
  p.name = name;
  p.provenance = provenance;
  for (int k = 0; k < kNumCostKinds; ++k) p.seconds_per[static_cast<std::size_t>(k)] = x[k];
  p.validate();
  return p;
}

ModelAccuracy model_accuracy(const std::vector<CostSample>& samples, const PlatformProfile& profile) {
  std::vector<double> ratio, err;
  double model_sum = 0, cpu_sum = 0;
  for (const CostSample& s : samples) {
    if (!(s.cpu_s > 0)) continue;
    const double m = modelled_seconds(s.counts, profile);
    ratio.push_back(m / s.cpu_s);
    err.push_back(std::abs(m / s.cpu_s - 1.0));
    model_sum += m;
    cpu_sum += s.cpu_s;
  }
  ModelAccuracy a;
  a.frames = ratio.size();
  if (ratio.empty()) return a;
  a.median_ratio = quantile(ratio, 0.5);
  a.p10_ratio = quantile(ratio, 0.1);
  a.p90_ratio = quantile(ratio, 0.9);
  a.median_abs_error = quantile(err, 0.5);
  a.p90_abs_error = quantile(err, 0.9);
  a.total_ratio = model_sum / cpu_sum;
  return a;
}

}  // namespace rappids
