// summary.json: the Summary as JSON.
#include "metrics/format_detail.hpp"
#include "metrics/report.hpp"

namespace rappids {
namespace {

// Every cause that occurs, by name.
nlohmann::json cause_counts_json(const CauseCounts& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const EndCause cause : kAllEndCauses)
    if (c[cause] > 0) j[std::string(to_string(cause))] = c[cause];
  return j;
}

using nlohmann::json;
using format_detail::json_number;

json interval_json(const ConfidenceInterval& i) { return json::array({json_number(i.lo), json_number(i.hi)}); }

json rate_json(const RateEstimate& r) {
  return json{{"k", r.k}, {"n", r.n}, {"rate", json_number(r.rate)}, {"ci95", interval_json(r.ci)}};
}

json sample_json(const SampleStats& s) {
  return json{{"n", s.n},
              {"mean", json_number(s.mean)},
              {"stddev", json_number(s.stddev)},
              {"min", json_number(s.min)},
              {"max", json_number(s.max)}};
}

json quantile_json(const QuantileStats& s) {
  return json{{"n", s.n},
              {"p50", json_number(s.p50)},
              {"p90", json_number(s.p90)},
              {"p99", json_number(s.p99)},
              {"max", json_number(s.max)},
              {"mean", json_number(s.mean)}};
}

json status_json(const StatusCounts& s) {
  return json{{"higher_cost", s.higher_cost},
              {"input_infeasible", s.input_infeasible},
              {"velocity_inadmissible", s.velocity_inadmissible},
              {"in_collision", s.in_collision},
              {"collision_free", s.collision_free}};
}

json mcnemar_json(const McNemarResult& m) {
  return json{{"b", m.b}, {"c", m.c}, {"p_value", json_number(m.p_value)}};
}

json bootstrap_json(const BootstrapResult& b) {
  return json{{"n", b.n}, {"estimate", json_number(b.estimate)}, {"ci", interval_json(b.ci)}};
}

json group_json(const GroupSummary& g) {
  return json{{"variant", g.variant},
              {"scene_set", g.scene_set},
              {"n", g.n},
              {"ends", json{{"reached", g.ends.reached},
                            {"collision", g.ends.collision},
                            {"timeout", g.ends.timeout},
                            {"diverged", g.ends.diverged},
                            {"error", g.ends.error}}},
              {"causes", cause_counts_json(g.causes)},
              {"success", rate_json(g.success)},
              {"collision_free", rate_json(g.collision_free)},
              {"time_to_goal_s", sample_json(g.time_to_goal_s)},
              {"path_length_m", sample_json(g.path_length_m)},
              {"mean_speed_mps", sample_json(g.mean_speed_mps)},
              {"min_clearance_m", sample_json(g.min_clearance_m)},
              {"max_axis_speed_mps", sample_json(g.max_axis_speed_mps)},
              {"mean_utility", sample_json(g.mean_utility)},
              {"squared_jerk_integral", sample_json(g.squared_jerk_integral)},
              {"latency_cpu_s", quantile_json(g.latency_cpu_s)},
              {"latency_wall_s", quantile_json(g.latency_wall_s)},
              {"candidates_per_frame", quantile_json(g.candidates_per_frame)},
              {"latency_from_episodes", g.latency_from_episodes},
              {"frames_planned", g.frames_planned},
              {"frames_without_trajectory", g.frames_without_trajectory},
              {"status_totals", status_json(g.status_totals)}};
}

json comparison_json(const PairedComparison& c) {
  return json{{"variant_a", c.variant_a},
              {"variant_b", c.variant_b},
              {"scene_set", c.scene_set},
              {"n_pairs", c.n_pairs},
              {"unpaired_a", c.unpaired_a},
              {"unpaired_b", c.unpaired_b},
              {"success_mcnemar", mcnemar_json(c.success)},
              {"collision_free_mcnemar", mcnemar_json(c.collision_free)},
              {"time_to_goal_diff_s", bootstrap_json(c.time_to_goal_diff_s)},
              {"latency_p50_diff_s", bootstrap_json(c.latency_p50_diff_s)},
              {"causes_a", cause_counts_json(c.causes_a)},
              {"causes_b", cause_counts_json(c.causes_b)}};
}

}  // namespace

nlohmann::json summary_to_json(const Summary& summary, const nlohmann::json& provenance) {
  json groups = json::array();
  for (const auto& g : summary.groups) groups.push_back(group_json(g));
  json comparisons = json::array();
  for (const auto& c : summary.comparisons) comparisons.push_back(comparison_json(c));
  return json{{"schema", std::string(kSummarySchema)},
              {"provenance", provenance},
              {"groups", std::move(groups)},
              {"comparisons", std::move(comparisons)}};
}

}  // namespace rappids
