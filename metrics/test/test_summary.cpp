// Aggregation on hand-built records against hand-computed rates, means,
// McNemar counts and paired differences; order independence; pairing rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "metrics/report.hpp"
#include "metrics/summary.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

EpisodeRecord make(const std::string& variant, const std::string& set, std::uint64_t idx, char outcome,
                   double ttg) {
  EpisodeRecord e;
  e.suite = "unit";
  e.variant = variant;
  e.scene_set = set;
  e.scene_seed = 1000 + idx;
  e.episode = idx;
  switch (outcome) {
    case 'R': e.end = EpisodeEnd::kReached; break;
    case 'C': e.end = EpisodeEnd::kCollision; break;
    case 'T': e.end = EpisodeEnd::kTimeout; break;
    case 'D': e.end = EpisodeEnd::kDiverged; break;
    default: e.end = EpisodeEnd::kError; break;
  }
  e.time_to_goal_s = outcome == 'R' ? ttg : kNaN;
  e.end_time_s = 20.0;
  e.path_length_m = 30.0 + static_cast<double>(idx);
  e.mean_speed_mps = 2.0;
  e.max_abs_v_W = {2.0 + 0.1 * static_cast<double>(idx), 0.5, 3.5 - 0.1 * static_cast<double>(idx)};
  e.min_clearance_m = 0.5 + 0.01 * static_cast<double>(idx);
  e.mean_utility = 10.0;
  e.squared_jerk_integral = 100.0;
  e.status_totals = {1, 2, 3, 4, 5};
  e.frames_planned = 3;
  e.frames_without_trajectory = idx % 2;
  return e;
}

// A:  R R R R R R R C C T      B:  R R R R C C E R C C   (episode 0..9)
// ttg_A = 10 + i, ttg_B = 12 + i; per-episode latency p50: A 3 ms, B 1 ms.
// A's frames: three planned frames with latencies (i+1, i+2, i+3) ms and
// one unplanned frame.
std::vector<EpisodeRecord> two_variants() {
  const std::string a = "RRRRRRRCCT", b = "RRRRCCERCC";
  std::vector<EpisodeRecord> out;
  for (std::uint64_t i = 0; i < 10; ++i) {
    EpisodeRecord ea = make("A", "s1", i, a[i], 10.0 + static_cast<double>(i));
    ea.latency_cpu_s.p50 = 3e-3;
    for (int k = 1; k <= 4; ++k) {
      FrameRecord f;
      f.t_s = 0.01 * k;
      f.planned = k <= 3;
      f.latency_cpu_s = f.planned ? 1e-3 * static_cast<double>(i + static_cast<std::uint64_t>(k)) : kNaN;
      f.latency_wall_s = f.latency_cpu_s;
      f.candidates_sampled = f.planned ? 100 * static_cast<std::uint64_t>(k) : 0;
      ea.frames.push_back(f);
    }
    out.push_back(ea);
    EpisodeRecord eb = make("B", "s1", i, b[i], 12.0 + static_cast<double>(i));
    eb.latency_cpu_s.p50 = 1e-3;
    out.push_back(eb);
  }
  // A second scene set that only A ran.
  for (std::uint64_t i = 0; i < 4; ++i) out.push_back(make("A", "s2", i, i == 0 ? 'D' : 'R', 15.0));
  return out;
}

SummaryOptions options() {
  SummaryOptions o;
  o.bootstrap.resamples = 500;
  o.bootstrap.seed = 42;
  return o;
}

TEST(Summary, GroupsHaveHandComputedRates) {
  const Summary s = summarize(two_variants(), options());
  ASSERT_EQ(s.groups.size(), 3u);
  const GroupSummary& a = s.groups[0];
  const GroupSummary& b = s.groups[1];
  const GroupSummary& a2 = s.groups[2];
  EXPECT_EQ(a.variant, "A");
  EXPECT_EQ(a.scene_set, "s1");
  EXPECT_EQ(b.variant, "B");
  EXPECT_EQ(b.scene_set, "s1");
  EXPECT_EQ(a2.variant, "A");
  EXPECT_EQ(a2.scene_set, "s2");

  EXPECT_EQ(a.n, 10u);
  EXPECT_EQ(a.ends.reached, 7u);
  EXPECT_EQ(a.ends.collision, 2u);
  EXPECT_EQ(a.ends.timeout, 1u);
  EXPECT_EQ(a.success.k, 7u);
  EXPECT_DOUBLE_EQ(a.success.rate, 0.7);
  EXPECT_EQ(a.collision_free.k, 8u);  // 7 reached + 1 timeout
  EXPECT_DOUBLE_EQ(a.collision_free.rate, 0.8);
  EXPECT_EQ(b.success.k, 5u);
  EXPECT_EQ(b.ends.error, 1u);
  // The error episode is no result: out of every rate (issue 11 defect 5).
  EXPECT_EQ(b.n, 10u);
  EXPECT_EQ(b.success.n, 9u);
  EXPECT_EQ(b.collision_free.k, 5u);
  EXPECT_EQ(b.collision_free.n, 9u);
  EXPECT_EQ(b.path_length_m.n, 9u);
  // Wilson 5 of 9: [0.2667, 0.8112].
  EXPECT_NEAR(b.success.ci.lo, 0.2667, 1e-4);
  EXPECT_NEAR(b.success.ci.hi, 0.8112, 1e-4);
  EXPECT_NEAR(b.collision_free.ci.lo, 0.2667, 1e-4);
  EXPECT_EQ(a2.ends.diverged, 1u);
  EXPECT_DOUBLE_EQ(a2.success.rate, 0.75);
  EXPECT_DOUBLE_EQ(a2.collision_free.rate, 1.0);  // diverged is not a collision
  EXPECT_EQ(a2.collision_free.ci.hi, 1.0);

  // Time to goal over successes only: A 10..16 -> 13 +- sqrt(28/6); B 12,13,14,15,19.
  EXPECT_EQ(a.time_to_goal_s.n, 7u);
  EXPECT_DOUBLE_EQ(a.time_to_goal_s.mean, 13.0);
  EXPECT_NEAR(a.time_to_goal_s.stddev, std::sqrt(28.0 / 6.0), 1e-12);
  EXPECT_DOUBLE_EQ(a.time_to_goal_s.min, 10.0);
  EXPECT_DOUBLE_EQ(a.time_to_goal_s.max, 16.0);
  EXPECT_EQ(b.time_to_goal_s.n, 5u);
  EXPECT_DOUBLE_EQ(b.time_to_goal_s.mean, 14.6);

  // Path length 30..39 over all episodes; worst per-axis speed max(2 + 0.1 i, 3.5 - 0.1 i).
  EXPECT_DOUBLE_EQ(a.path_length_m.mean, 34.5);
  EXPECT_DOUBLE_EQ(a.max_axis_speed_mps.max, 3.5);
  EXPECT_NEAR(a.max_axis_speed_mps.min, 2.8, 1e-12);  // i = 7, 8: max(2.7, 2.8), max(2.8, 2.7)
  EXPECT_DOUBLE_EQ(a.min_clearance_m.min, 0.5);
  EXPECT_DOUBLE_EQ(a.mean_utility.mean, 10.0);

  // Latency pooled over the 30 planned frames of A: values i + k ms, k = 1..3.
  EXPECT_EQ(a.latency_cpu_s.n, 30u);
  EXPECT_NEAR(a.latency_cpu_s.max, 12e-3, 1e-15);
  // Sorted pooled sample: 1, 2, 2, 3, 3, 3, 4, 4, 4, ... (ms); 30 values,
  // h = 14.5 for the median: the 15th and 16th smallest are 6 and 7 -> 6.5.
  // Count check: values <= 6 are 1 + 2 + 3 * 4 = 15.
  EXPECT_NEAR(a.latency_cpu_s.p50, 6.5e-3, 1e-15);
  EXPECT_NEAR(a.latency_cpu_s.mean, 6.5e-3, 1e-15);  // mean of i + k = 4.5 + 2
  // B kept no frames: its latency is the episodes' (only p50 = 1 ms is set).
  EXPECT_FALSE(a.latency_from_episodes);
  EXPECT_TRUE(b.latency_from_episodes);
  EXPECT_EQ(b.latency_cpu_s.n, 30u);
  EXPECT_DOUBLE_EQ(b.latency_cpu_s.p50, 1e-3);
  EXPECT_TRUE(std::isnan(b.latency_cpu_s.p90));
  EXPECT_DOUBLE_EQ(b.candidates_per_frame.mean, 5.0);  // 15 candidates over 3 planned frames
  EXPECT_EQ(a.candidates_per_frame.n, 30u);
  EXPECT_DOUBLE_EQ(a.candidates_per_frame.mean, 200.0);
  EXPECT_DOUBLE_EQ(a.candidates_per_frame.max, 300.0);

  EXPECT_EQ(a.frames_planned, 30u);
  EXPECT_EQ(a.frames_without_trajectory, 5u);
  EXPECT_EQ(a.status_totals, (StatusCounts{10, 20, 30, 40, 50}));
}

TEST(Summary, PairedComparisonHandCounts) {
  const Summary s = summarize(two_variants(), options());
  ASSERT_EQ(s.comparisons.size(), 1u);  // only s1 has two variants
  const PairedComparison& c = s.comparisons[0];
  EXPECT_EQ(c.variant_a, "A");
  EXPECT_EQ(c.variant_b, "B");
  EXPECT_EQ(c.scene_set, "s1");
  // B's error episode 6 is no result: A's episode 6 stays unpaired.
  EXPECT_EQ(c.n_pairs, 9u);
  EXPECT_EQ(c.unpaired_a, 1u);
  EXPECT_EQ(c.unpaired_b, 0u);
  // Success: A only at 4, 5; B only at 7. p = 2 P[Bin(3, .5) <= 1] = 1.
  EXPECT_EQ(c.success.b, 2u);
  EXPECT_EQ(c.success.c, 1u);
  EXPECT_NEAR(c.success.p_value, 1.0, 1e-12);
  // Collision-free: A only at 4, 5, 9; B only at 7. p = 2 P[Bin(4, .5) <= 1] = 10/16.
  EXPECT_EQ(c.collision_free.b, 3u);
  EXPECT_EQ(c.collision_free.c, 1u);
  EXPECT_NEAR(c.collision_free.p_value, 0.625, 1e-12);
  // Both reached at 0..3, each A 2 s faster.
  EXPECT_EQ(c.time_to_goal_diff_s.n, 4u);
  EXPECT_DOUBLE_EQ(c.time_to_goal_diff_s.estimate, -2.0);
  EXPECT_DOUBLE_EQ(c.time_to_goal_diff_s.ci.lo, -2.0);
  EXPECT_DOUBLE_EQ(c.time_to_goal_diff_s.ci.hi, -2.0);
  EXPECT_EQ(c.latency_p50_diff_s.n, 9u);
  EXPECT_NEAR(c.latency_p50_diff_s.estimate, 2e-3, 1e-15);
}

TEST(Summary, IndependentOfRecordOrder) {
  auto eps = two_variants();
  const std::string ref = summary_to_json(summarize(eps, options()), {}).dump();
  std::reverse(eps.begin(), eps.end());
  EXPECT_EQ(summary_to_json(summarize(eps, options()), {}).dump(), ref);
  std::rotate(eps.begin(), eps.begin() + 7, eps.end());
  EXPECT_EQ(summary_to_json(summarize(eps, options()), {}).dump(), ref);
}

TEST(Summary, BootstrapIsSeededAndSensitiveToTheSeed) {
  auto eps = two_variants();
  for (auto& e : eps) {  // make the time differences vary
    if (e.variant == "B" && e.end == EpisodeEnd::kReached) e.time_to_goal_s += 0.3 * static_cast<double>(e.episode);
  }
  const auto c1 = summarize(eps, options()).comparisons.at(0).time_to_goal_diff_s;
  const auto c2 = summarize(eps, options()).comparisons.at(0).time_to_goal_diff_s;
  EXPECT_EQ(c1.ci.lo, c2.ci.lo);
  EXPECT_EQ(c1.ci.hi, c2.ci.hi);
  EXPECT_LT(c1.ci.lo, c1.ci.hi);
  // Differences -2, -2.3, -2.6, -2.9: mean -2.45; the interval lies within the range.
  EXPECT_NEAR(c1.estimate, -2.45, 1e-12);
  EXPECT_GE(c1.ci.lo, -2.9);
  EXPECT_LE(c1.ci.hi, -2.0);
  SummaryOptions other = options();
  other.bootstrap.seed = 43;
  const auto c3 = summarize(eps, other).comparisons.at(0).time_to_goal_diff_s;
  EXPECT_TRUE(c3.ci.lo != c1.ci.lo || c3.ci.hi != c1.ci.hi);
}

TEST(Summary, PairingRulesAndBaseline) {
  auto eps = two_variants();
  eps.push_back(make("A", "s1", 10, 'R', 11.0));  // no partner in B
  eps.push_back(make("C", "s1", 0, 'R', 9.0));
  eps.push_back(make("C", "s1", 1, 'C', 0.0));
  SummaryOptions o = options();
  o.baseline = "B";
  const Summary s = summarize(eps, o);
  ASSERT_EQ(s.comparisons.size(), 2u);
  EXPECT_EQ(s.comparisons[0].variant_a, "A");
  EXPECT_EQ(s.comparisons[0].variant_b, "B");
  EXPECT_EQ(s.comparisons[0].unpaired_a, 2u);  // episode 10, and 6 (B's error episode is no result)
  EXPECT_EQ(s.comparisons[0].n_pairs, 9u);
  EXPECT_EQ(s.comparisons[1].variant_a, "C");
  EXPECT_EQ(s.comparisons[1].variant_b, "B");
  EXPECT_EQ(s.comparisons[1].n_pairs, 2u);
  EXPECT_EQ(s.comparisons[1].unpaired_b, 7u);  // B's 10 episodes less 2 paired, less its error
  EXPECT_EQ(s.comparisons[1].success.b, 0u);  // both reached at 0
  EXPECT_EQ(s.comparisons[1].success.c, 1u);  // B reached at 1, C collided
  // Without a baseline: all pairs (A,B), (A,C), (B,C).
  EXPECT_EQ(summarize(eps, options()).comparisons.size(), 3u);
  o.baseline = "Z";
  EXPECT_THROW(summarize(eps, o), std::invalid_argument);
  // Two episodes of one variant with the same key make the pairing ambiguous.
  eps.push_back(make("B", "s1", 3, 'R', 11.0));
  EXPECT_THROW(summarize(eps, options()), std::invalid_argument);
}

TEST(Summary, EmptyInput) {
  const Summary s = summarize({}, options());
  EXPECT_TRUE(s.groups.empty());
  EXPECT_TRUE(s.comparisons.empty());
  EXPECT_THROW(summarize_group({}), std::invalid_argument);
}

}  // namespace
}  // namespace rappids

namespace rappids {
namespace {

// Records without frames: the group's latency comes from the episodes'
// summaries. Against the same records with frames: the frame-weighted mean
// and the max are exact, and with one episode per group so are the
// quantiles; the candidates per frame are all candidates / planned frames.
TEST(Summary, LatencyFromEpisodeSummariesWhenFramesAreOff) {
  std::vector<EpisodeRecord> with_frames;
  for (std::uint64_t i = 0; i < 5; ++i) {
    EpisodeRecord e = make("A", "s1", i, 'R', 10.0);
    e.frames_planned = 0;
    e.status_totals = {};
    for (int k = 0; k < 7 + static_cast<int>(i); ++k) {
      FrameRecord f;
      f.t_s = 0.03 * k;
      f.planned = k % 3 != 2;
      f.latency_cpu_s = f.planned ? 1e-4 * static_cast<double>((k * 7 + static_cast<int>(i) * 3) % 11 + 1) : kNaN;
      f.candidates_sampled = f.planned ? 50 + 10 * static_cast<std::uint64_t>(k) : 0;
      if (f.planned) {
        ++e.frames_planned;
        e.status_totals.higher_cost += f.candidates_sampled;  // every candidate gets one status
      }
      e.frames.push_back(f);
    }
    e.latency_cpu_s = summarize_latency(e.frames);
    with_frames.push_back(e);
  }
  std::vector<EpisodeRecord> without = with_frames;
  for (auto& e : without) e.frames.clear();

  const GroupSummary pooled = summarize_group({&with_frames[0], &with_frames[1], &with_frames[2], &with_frames[3],
                                               &with_frames[4]});
  const GroupSummary from_eps = summarize_group({&without[0], &without[1], &without[2], &without[3], &without[4]});
  EXPECT_FALSE(pooled.latency_from_episodes);
  EXPECT_TRUE(from_eps.latency_from_episodes);
  EXPECT_EQ(from_eps.latency_cpu_s.n, pooled.latency_cpu_s.n);
  EXPECT_NEAR(from_eps.latency_cpu_s.mean, pooled.latency_cpu_s.mean, 1e-15);
  EXPECT_EQ(from_eps.latency_cpu_s.max, pooled.latency_cpu_s.max);
  EXPECT_EQ(from_eps.candidates_per_frame.n, pooled.candidates_per_frame.n);
  EXPECT_NEAR(from_eps.candidates_per_frame.mean, pooled.candidates_per_frame.mean, 1e-12);
  EXPECT_TRUE(std::isnan(from_eps.candidates_per_frame.p50));
  EXPECT_TRUE(std::isnan(from_eps.latency_wall_s.p50));
  // p50 of the episode p50s.
  std::vector<double> p50s;
  for (const auto& e : without) p50s.push_back(e.latency_cpu_s.p50);
  std::sort(p50s.begin(), p50s.end());
  EXPECT_EQ(from_eps.latency_cpu_s.p50, p50s[2]);

  for (std::uint64_t i = 0; i < 5; ++i) {
    const GroupSummary one_pooled = summarize_group({&with_frames[i]});
    const GroupSummary one = summarize_group({&without[i]});
    EXPECT_EQ(one.latency_cpu_s.p50, one_pooled.latency_cpu_s.p50);
    EXPECT_EQ(one.latency_cpu_s.p90, one_pooled.latency_cpu_s.p90);
    EXPECT_EQ(one.latency_cpu_s.p99, one_pooled.latency_cpu_s.p99);
  }
  // The tables mark such cells and say why.
  Summary s = summarize(without, SummaryOptions{});
  const std::string md = tables_markdown(s, nlohmann::json::object());
  EXPECT_NE(md.find(" *"), std::string::npos);
  EXPECT_NE(md.find("no per-frame records"), std::string::npos);
}

}  // namespace
}  // namespace rappids
