// summary.csv: one row per (scene_set, variant), every field a column.
#include <string>
#include <vector>

#include "metrics/format_detail.hpp"
#include "metrics/report.hpp"

namespace rappids {
namespace {

using format_detail::shortest;

// RFC 4180 quoting of a text cell.
std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out.push_back('"');
    out.push_back(ch);
  }
  out.push_back('"');
  return out;
}

// A row under construction: header names and cells appended side by side.
struct Row {
  std::vector<std::string> names, cells;
  void text(const std::string& name, const std::string& v) { add(name, csv_text(v)); }
  void count(const std::string& name, std::uint64_t v) { add(name, std::to_string(v)); }
  void number(const std::string& name, double v) { add(name, shortest(v)); }
  void rate(const std::string& name, const RateEstimate& r) {
    count(name + "_k", r.k);
    count(name + "_n", r.n);
    number(name + "_rate", r.rate);
    number(name + "_ci_lo", r.ci.lo);
    number(name + "_ci_hi", r.ci.hi);
  }
  void sample(const std::string& name, const SampleStats& s) {
    count(name + "_n", s.n);
    number(name + "_mean", s.mean);
    number(name + "_sd", s.stddev);
    number(name + "_min", s.min);
    number(name + "_max", s.max);
  }
  void quantiles(const std::string& name, const QuantileStats& s) {
    count(name + "_n", s.n);
    number(name + "_p50", s.p50);
    number(name + "_p90", s.p90);
    number(name + "_p99", s.p99);
    number(name + "_max", s.max);
    number(name + "_mean", s.mean);
  }
  void add(const std::string& name, std::string cell) {
    names.push_back(name);
    cells.push_back(std::move(cell));
  }
};

Row group_row(const GroupSummary& g) {
  Row r;
  r.text("scene_set", g.scene_set);
  r.text("variant", g.variant);
  r.count("n", g.n);
  r.count("ends_reached", g.ends.reached);
  r.count("ends_collision", g.ends.collision);
  r.count("ends_timeout", g.ends.timeout);
  r.count("ends_diverged", g.ends.diverged);
  r.count("ends_error", g.ends.error);
  r.rate("success", g.success);
  r.rate("collision_free", g.collision_free);
  r.sample("time_to_goal_s", g.time_to_goal_s);
  r.sample("path_length_m", g.path_length_m);
  r.sample("mean_speed_mps", g.mean_speed_mps);
  r.sample("min_clearance_m", g.min_clearance_m);
  r.sample("max_axis_speed_mps", g.max_axis_speed_mps);
  r.sample("mean_utility", g.mean_utility);
  r.sample("squared_jerk_integral", g.squared_jerk_integral);
  r.quantiles("latency_cpu_s", g.latency_cpu_s);
  r.quantiles("latency_wall_s", g.latency_wall_s);
  r.quantiles("candidates_per_frame", g.candidates_per_frame);
  r.count("latency_from_episodes", g.latency_from_episodes ? 1 : 0);
  r.count("frames_planned", g.frames_planned);
  r.count("frames_without_trajectory", g.frames_without_trajectory);
  r.count("status_higher_cost", g.status_totals.higher_cost);
  r.count("status_input_infeasible", g.status_totals.input_infeasible);
  r.count("status_velocity_inadmissible", g.status_totals.velocity_inadmissible);
  r.count("status_in_collision", g.status_totals.in_collision);
  r.count("status_collision_free", g.status_totals.collision_free);
  return r;
}

void append_line(std::string& out, const std::vector<std::string>& cells) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out.push_back(',');
    out += cells[i];
  }
  out.push_back('\n');
}

}  // namespace

std::string summary_csv(const Summary& summary, const nlohmann::json& provenance) {
  std::string out = format_detail::prefix_lines("provenance: " + format_detail::provenance_text(provenance), "# ");
  // The header comes from the row builder itself, so names and cells cannot drift apart.
  append_line(out, group_row(GroupSummary{}).names);
  for (const auto& g : summary.groups) append_line(out, group_row(g).cells);
  return out;
}

}  // namespace rappids
