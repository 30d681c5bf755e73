#pragma once
// Aggregation of episode records into per-(variant, scene set) summaries and
// paired comparisons between variants. The output is independent of the
// order of the input records: groups are sorted by (scene_set, variant) and
// pairs by (scene_seed, episode).
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "metrics/records.hpp"
#include "metrics/statistics.hpp"

#include "scenes/random.hpp"  // fnv1a64

namespace rappids {

/// k of n with its Wilson 95 % interval; rate is NaN when n = 0.
struct RateEstimate {
  std::uint64_t k = 0;
  std::uint64_t n = 0;
  double rate = std::numeric_limits<double>::quiet_NaN();
  ConfidenceInterval ci;
};

/// Descriptive statistics of a sample of per-episode values (NaN values skipped).
struct SampleStats {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t n = 0;  ///< number of non-NaN values
  double mean = kNaN, stddev = kNaN, min = kNaN, max = kNaN;
};

/// Type-7 quantiles of a pooled sample (e.g. all planned frames of a group).
struct QuantileStats {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t n = 0;  ///< number of values
  double p50 = kNaN, p90 = kNaN, p99 = kNaN, max = kNaN, mean = kNaN;
};

/// Counts of each episode end.
struct EndCounts {
  std::uint64_t reached = 0, collision = 0, timeout = 0, diverged = 0, error = 0;
};

/// Episodes per end cause, indexed by the cause's position in kAllEndCauses.
struct CauseCounts {
  std::array<std::uint64_t, std::size(kAllEndCauses)> n{};
  std::uint64_t& operator[](EndCause c) { return n[index(c)]; }
  std::uint64_t operator[](EndCause c) const { return n[index(c)]; }
  static std::size_t index(EndCause c) {
    for (std::size_t i = 0; i < std::size(kAllEndCauses); ++i)
      if (kAllEndCauses[i] == c) return i;
    return std::size(kAllEndCauses) - 1;  // unreachable: every cause is listed
  }
};

/// Everything the tables show for one (variant, scene set).
struct GroupSummary {
  std::string variant;
  std::string scene_set;
  std::uint64_t n = 0;          ///< episodes, error episodes included
  EndCounts ends;
  CauseCounts causes;           ///< why they ended (metrics/end_cause.hpp)
  // An error episode (the run threw: out of memory, a bug) is not a result:
  // it is counted in n and ends.error only, and left out of every rate,
  // statistic and pairing below.
  RateEstimate success;         ///< end == reached, over the n - ends.error results
  RateEstimate collision_free;  ///< end != collision, over the n - ends.error results
  SampleStats time_to_goal_s;   ///< over successful episodes [s]
  SampleStats path_length_m;
  SampleStats mean_speed_mps;
  SampleStats min_clearance_m;
  SampleStats max_axis_speed_mps;     ///< per episode max(max_abs_v_W) [m/s]
  SampleStats mean_utility;           ///< per-episode mean utility of executed trajectories
  SampleStats squared_jerk_integral;  ///< [m^2/s^5]
  QuantileStats latency_cpu_s;        ///< over all planned frames carrying a latency [s]
  QuantileStats latency_wall_s;       ///< over all planned frames carrying a latency [s]
  QuantileStats candidates_per_frame; ///< candidates_sampled over all planned frames
  /// The records kept no frames (record_frames: false): latency_cpu_s is then
  /// built from each episode's LatencySummary instead: p50 / p90 / p99 are the
  /// medians over episodes of the episodes' p50 / p90 / p99, max the largest
  /// episode max, mean the frame-weighted mean of the episode means (exact),
  /// n the planned frames; latency_wall_s stays empty; candidates_per_frame
  /// has only its mean (all candidates / planned frames, exact) and n.
  bool latency_from_episodes = false;
  std::uint64_t frames_planned = 0;             ///< sum of EpisodeRecord::frames_planned
  std::uint64_t frames_without_trajectory = 0;  ///< sum of the fallback counts
  StatusCounts status_totals;                   ///< sum of EpisodeRecord::status_totals
};

/// Paired comparison of variant A against variant B on one scene set, over
/// the episodes both ran with identical (scene_set, scene_seed, episode).
/// Differences are A - B.
struct PairedComparison {
  std::string variant_a;
  std::string variant_b;
  std::string scene_set;
  std::uint64_t n_pairs = 0;
  std::uint64_t unpaired_a = 0;  ///< episodes of A without a partner in B
  std::uint64_t unpaired_b = 0;  ///< episodes of B without a partner in A
  /// b = A reached and B did not, c = B reached and A did not.
  McNemarResult success;
  /// On the collision-free outcome: b = A collision-free and B not, c = the reverse.
  McNemarResult collision_free;
  /// mean(ttg_A - ttg_B) over pairs where both reached [s].
  BootstrapResult time_to_goal_diff_s;
  /// mean(p50_A - p50_B) of per-episode CPU latency p50 over pairs where both are defined [s].
  BootstrapResult latency_p50_diff_s;
  /// End causes over the pairs, of A and of B: which causes the change moves.
  CauseCounts causes_a, causes_b;
};

/// Options of summarize().
struct SummaryOptions {
  /// Variant every other variant is compared against (A = other, B =
  /// baseline). Empty: every unordered pair, A < B alphabetically.
  std::string baseline;
  BootstrapOptions bootstrap;  ///< resamples, confidence, base seed
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

struct Summary {
  std::vector<GroupSummary> groups;            ///< sorted by (scene_set, variant)
  std::vector<PairedComparison> comparisons;   ///< sorted by (scene_set, variant_a, variant_b)
};

/// Summary of one group's episodes (all must share variant and scene_set;
/// throws std::invalid_argument otherwise or when empty).
GroupSummary summarize_group(const std::vector<const EpisodeRecord*>& episodes);

/// Paired comparison of variant_a vs variant_b on scene_set. The bootstrap
/// seed of each metric is derive_seed({options.seed, kBootstrap,
/// fnv1a(scene_set), fnv1a(variant_a), fnv1a(variant_b), metric id}).
/// Throws std::invalid_argument when a variant has two episodes with the
/// same key (the pairing would be ambiguous).
PairedComparison compare_paired(const std::vector<EpisodeRecord>& episodes, const std::string& variant_a,
                                const std::string& variant_b, const std::string& scene_set,
                                const BootstrapOptions& options);

/// Groups, then compares variants pairwise on every scene set both ran.
/// A baseline that does not occur in the records is an error.
Summary summarize(const std::vector<EpisodeRecord>& episodes, const SummaryOptions& options = {});


}  // namespace rappids
