#include "metrics/summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "scenes/random.hpp"

namespace rappids {
namespace {

RateEstimate rate(std::uint64_t k, std::uint64_t n) {
  RateEstimate r;
  r.k = k;
  r.n = n;
  if (n > 0) r.rate = static_cast<double>(k) / static_cast<double>(n);
  r.ci = wilson_interval(k, n);
  return r;
}

SampleStats sample_stats(std::vector<double> xs) {
  std::erase_if(xs, [](double x) { return std::isnan(x); });
  SampleStats s;
  s.n = xs.size();
  if (xs.empty()) return s;
  s.mean = mean(xs);
  s.stddev = stddev(xs);
  const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

QuantileStats quantile_stats(const std::vector<double>& xs) {
  QuantileStats s;
  s.n = xs.size();
  if (xs.empty()) return s;
  assign_tail(s, tail_summary(xs));
  return s;
}

bool collision_free(const EpisodeRecord& e) {
  return e.end != EpisodeEnd::kCollision && e.end != EpisodeEnd::kError;
}

using PairKey = std::pair<std::uint64_t, std::uint64_t>;  // (scene_seed, episode)

std::map<PairKey, const EpisodeRecord*> index_of(const std::vector<EpisodeRecord>& episodes,
                                                 const std::string& variant, const std::string& scene_set) {
  std::map<PairKey, const EpisodeRecord*> idx;
  for (const auto& e : episodes) {
    if (e.variant != variant || e.scene_set != scene_set) continue;
    if (e.end == EpisodeEnd::kError) continue;  // not a result: never paired
    if (!idx.emplace(PairKey{e.scene_seed, e.episode}, &e).second) {
      throw std::invalid_argument("compare_paired: variant '" + variant + "' has two episodes on scene_set '" +
                                  scene_set + "', seed " + std::to_string(e.scene_seed) + ", episode " +
                                  std::to_string(e.episode));
    }
  }
  return idx;
}

enum class Metric : std::uint64_t { kTimeToGoal = 1, kLatencyP50 = 2 };

double median(std::vector<double> xs) { return quantile_stats(xs).p50; }

// Latency and candidates of a group whose records kept no frames, from the
// episodes' own summaries (GroupSummary::latency_from_episodes).
void from_episode_latency(GroupSummary& g, const std::vector<const EpisodeRecord*>& episodes) {
  std::vector<double> p50, p90, p99;
  double max = -std::numeric_limits<double>::infinity(), weighted = 0.0;
  std::uint64_t frames = 0;
  for (const EpisodeRecord* e : episodes) {
    const LatencySummary& l = e->latency_cpu_s;
    if (e->frames_planned == 0 || std::isnan(l.p50)) continue;
    p50.push_back(l.p50);
    if (!std::isnan(l.p90)) p90.push_back(l.p90);
    if (!std::isnan(l.p99)) p99.push_back(l.p99);
    if (!std::isnan(l.max)) max = std::max(max, l.max);
    weighted += l.mean * static_cast<double>(e->frames_planned);  // NaN mean -> NaN: not exact
    frames += e->frames_planned;
  }
  const StatusCounts& t = g.status_totals;
  g.candidates_per_frame = QuantileStats{};
  g.candidates_per_frame.n = g.frames_planned;
  g.candidates_per_frame.mean = static_cast<double>(t.higher_cost + t.input_infeasible + t.velocity_inadmissible +
                                                    t.in_collision + t.collision_free) /
                                static_cast<double>(g.frames_planned);
  g.latency_from_episodes = true;
  if (frames == 0) return;
  g.latency_cpu_s.n = frames;
  g.latency_cpu_s.p50 = median(std::move(p50));
  g.latency_cpu_s.p90 = median(std::move(p90));
  g.latency_cpu_s.p99 = median(std::move(p99));
  g.latency_cpu_s.max = std::isinf(max) ? std::numeric_limits<double>::quiet_NaN() : max;
  g.latency_cpu_s.mean = weighted / static_cast<double>(frames);
}

}  // namespace

void SummaryOptions::validate() const { bootstrap.validate(); }

GroupSummary summarize_group(const std::vector<const EpisodeRecord*>& episodes) {
  if (episodes.empty()) throw std::invalid_argument("summarize_group: no episodes");
  GroupSummary g;
  g.variant = episodes.front()->variant;
  g.scene_set = episodes.front()->scene_set;
  g.n = episodes.size();
  std::uint64_t n_cf = 0;
  std::vector<double> ttg, path, speed, clearance, axis, utility, jerk, lat_cpu, lat_wall, cand;
  for (const EpisodeRecord* e : episodes) {
    if (e->variant != g.variant || e->scene_set != g.scene_set) {
      throw std::invalid_argument("summarize_group: episode of (" + e->variant + ", " + e->scene_set +
                                  ") in group (" + g.variant + ", " + g.scene_set + ")");
    }
    switch (e->end) {
      case EpisodeEnd::kReached: ++g.ends.reached; break;
      case EpisodeEnd::kCollision: ++g.ends.collision; break;
      case EpisodeEnd::kTimeout: ++g.ends.timeout; break;
      case EpisodeEnd::kDiverged: ++g.ends.diverged; break;
      case EpisodeEnd::kError: ++g.ends.error; break;
    }
    ++g.causes[e->cause];
    if (e->end == EpisodeEnd::kError) continue;  // not a result: in no rate or statistic
    if (collision_free(*e)) ++n_cf;
    if (e->end == EpisodeEnd::kReached) ttg.push_back(e->time_to_goal_s);
    path.push_back(e->path_length_m);
    speed.push_back(e->mean_speed_mps);
    clearance.push_back(e->min_clearance_m);
    // NaN-propagating max over the axes: an undefined axis leaves it undefined.
    const Eigen::Vector3d& v = e->max_abs_v_W;
    axis.push_back(v.hasNaN() ? std::numeric_limits<double>::quiet_NaN() : v.maxCoeff());
    utility.push_back(e->mean_utility);
    jerk.push_back(e->squared_jerk_integral);
    g.frames_planned += e->frames_planned;
    g.frames_without_trajectory += e->frames_without_trajectory;
    g.status_totals += e->status_totals;
    for (const FrameRecord& f : e->frames) {
      if (!f.planned) continue;
      cand.push_back(static_cast<double>(f.candidates_sampled));
      if (!std::isnan(f.latency_cpu_s)) lat_cpu.push_back(f.latency_cpu_s);
      if (!std::isnan(f.latency_wall_s)) lat_wall.push_back(f.latency_wall_s);
    }
  }
  const std::uint64_t results = g.n - g.ends.error;
  g.success = rate(g.ends.reached, results);
  g.collision_free = rate(n_cf, results);
  g.time_to_goal_s = sample_stats(std::move(ttg));
  g.path_length_m = sample_stats(std::move(path));
  g.mean_speed_mps = sample_stats(std::move(speed));
  g.min_clearance_m = sample_stats(std::move(clearance));
  g.max_axis_speed_mps = sample_stats(std::move(axis));
  g.mean_utility = sample_stats(std::move(utility));
  g.squared_jerk_integral = sample_stats(std::move(jerk));
  g.latency_cpu_s = quantile_stats(lat_cpu);
  g.latency_wall_s = quantile_stats(lat_wall);
  g.candidates_per_frame = quantile_stats(cand);
  if (cand.empty() && g.frames_planned > 0) from_episode_latency(g, episodes);
  return g;
}

PairedComparison compare_paired(const std::vector<EpisodeRecord>& episodes, const std::string& variant_a,
                                const std::string& variant_b, const std::string& scene_set,
                                const BootstrapOptions& options) {
  options.validate();
  PairedComparison pc;
  pc.variant_a = variant_a;
  pc.variant_b = variant_b;
  pc.scene_set = scene_set;
  const auto ia = index_of(episodes, variant_a, scene_set);
  const auto ib = index_of(episodes, variant_b, scene_set);
  std::uint64_t sb = 0, sc = 0, cb = 0, cc = 0;
  std::vector<double> ttg_a, ttg_b, lat_a, lat_b;
  for (const auto& [key, ea] : ia) {  // ascending key order
    const auto it = ib.find(key);
    if (it == ib.end()) {
      ++pc.unpaired_a;
      continue;
    }
    const EpisodeRecord* eb = it->second;
    ++pc.n_pairs;
    ++pc.causes_a[ea->cause];
    ++pc.causes_b[eb->cause];
    const bool ra = ea->end == EpisodeEnd::kReached, rb = eb->end == EpisodeEnd::kReached;
    if (ra && !rb) ++sb;
    if (!ra && rb) ++sc;
    const bool fa = collision_free(*ea), fb = collision_free(*eb);
    if (fa && !fb) ++cb;
    if (!fa && fb) ++cc;
    if (ra && rb) {
      ttg_a.push_back(ea->time_to_goal_s);
      ttg_b.push_back(eb->time_to_goal_s);
    }
    if (!std::isnan(ea->latency_cpu_s.p50) && !std::isnan(eb->latency_cpu_s.p50)) {
      lat_a.push_back(ea->latency_cpu_s.p50);
      lat_b.push_back(eb->latency_cpu_s.p50);
    }
  }
  pc.unpaired_b = ib.size() - pc.n_pairs;
  pc.success = mcnemar_exact(sb, sc);
  pc.collision_free = mcnemar_exact(cb, cc);
  const auto seeded = [&](Metric m) {
    BootstrapOptions o = options;
    o.seed = derive_seed({options.seed, purpose(SeedPurpose::kBootstrap), fnv1a64(scene_set),
                          fnv1a64(variant_a), fnv1a64(variant_b), static_cast<std::uint64_t>(m)});
    return o;
  };
  pc.time_to_goal_diff_s = paired_bootstrap_mean_diff(ttg_a, ttg_b, seeded(Metric::kTimeToGoal));
  pc.latency_p50_diff_s = paired_bootstrap_mean_diff(lat_a, lat_b, seeded(Metric::kLatencyP50));
  return pc;
}

Summary summarize(const std::vector<EpisodeRecord>& episodes, const SummaryOptions& options) {
  options.validate();
  std::map<std::pair<std::string, std::string>, std::vector<const EpisodeRecord*>> groups;  // (scene_set, variant)
  std::map<std::string, std::set<std::string>> variants_of_set;
  std::set<std::string> all_variants;
  for (const auto& e : episodes) {
    groups[{e.scene_set, e.variant}].push_back(&e);
    variants_of_set[e.scene_set].insert(e.variant);
    all_variants.insert(e.variant);
  }
  if (!options.baseline.empty() && !all_variants.contains(options.baseline)) {
    throw std::invalid_argument("SummaryOptions.baseline = '" + options.baseline +
                                "' is not a variant of the records");
  }
  Summary s;
  for (auto& [key, eps] : groups) {
    // Group statistics must not depend on record order either.
    std::sort(eps.begin(), eps.end(), [](const EpisodeRecord* a, const EpisodeRecord* b) {
      return std::tie(a->scene_seed, a->episode, a->suite, a->episode_seed) <
             std::tie(b->scene_seed, b->episode, b->suite, b->episode_seed);
    });
    s.groups.push_back(summarize_group(eps));
  }
  for (const auto& [set, vars] : variants_of_set) {
    const std::vector<std::string> v(vars.begin(), vars.end());
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::size_t j = i + 1; j < v.size(); ++j) {
        if (options.baseline.empty()) {
          s.comparisons.push_back(compare_paired(episodes, v[i], v[j], set, options.bootstrap));
        } else if (v[j] == options.baseline) {
          s.comparisons.push_back(compare_paired(episodes, v[i], v[j], set, options.bootstrap));
        } else if (v[i] == options.baseline) {
          s.comparisons.push_back(compare_paired(episodes, v[j], v[i], set, options.bootstrap));
        }
      }
    }
  }
  std::sort(s.comparisons.begin(), s.comparisons.end(), [](const PairedComparison& a, const PairedComparison& b) {
    return std::tie(a.scene_set, a.variant_a, a.variant_b) < std::tie(b.scene_set, b.variant_a, b.variant_b);
  });
  return s;
}

}  // namespace rappids
