#pragma once
// Fitting a platform profile (planners/cost_model.hpp) on the machine that
// runs: per planned frame, the planner's operation counts and its measured
// thread CPU time; the profile is the non-negative least-squares fit of
// seconds per operation kind, in relative terms (each frame's equation
// divided by its measured time, so that short and long frames count
// alike: the fit aims at a modelled/measured ratio of 1). A least-absolute
// (reweighted) fit was tried: on the loaded reference machine it did not
// model better (fitted frames: median ratio 0.85, p90 error 65 %, against
// 0.91 and 54 %). `rappids-bench calibrate` drives it.
#include <string>
#include <vector>

#include "bench/harness/episode_observer.hpp"
#include "planners/cost_model.hpp"

namespace rappids {

/// One planned frame: what the planner did and how long it took.
struct CostSample {
  PlanCostCounts counts;
  double cpu_s = 0;  ///< measured planner thread CPU time [s]
};

/// Keeps a CostSample of every planned frame it sees.
class CostSampleCollector : public EpisodeObserver {
 public:
  void on_frame(const FrameEvent& e) override {
    if (e.plan && e.record.planned && e.record.latency_cpu_s > 0)
      samples_.push_back({e.plan->cost, e.record.latency_cpu_s});
  }
  const std::vector<CostSample>& samples() const { return samples_; }

 private:
  std::vector<CostSample> samples_;
};

/// Writes `samples` as CSV (atomically): a header `cpu_s,<kind>,...` (the
/// CostKind names), then one row per frame. For studying the model.
void write_cost_samples_csv(const std::string& path, const std::vector<CostSample>& samples);

/// The relative NNLS fit over `samples` (at least one with cpu_s > 0;
/// std::invalid_argument otherwise). Kinds never counted get 0.
PlatformProfile fit_profile(const std::vector<CostSample>& samples, const std::string& name,
                            const std::string& provenance);

/// How well `profile` models `samples`: ratio = modelled / measured per frame.
struct ModelAccuracy {
  std::size_t frames = 0;
  double median_ratio = 0;     ///< median of modelled / measured
  double p10_ratio = 0, p90_ratio = 0;
  double median_abs_error = 0; ///< median of |ratio - 1|
  double p90_abs_error = 0;    ///< 90th percentile of |ratio - 1|
  double total_ratio = 0;      ///< sum modelled / sum measured
};
ModelAccuracy model_accuracy(const std::vector<CostSample>& samples, const PlatformProfile& profile);

}  // namespace rappids
