// tables.md and tables.tex: one table model per scene set, two renderers.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "metrics/format_detail.hpp"
#include "metrics/report.hpp"

namespace rappids {
namespace {

using format_detail::fixed;
using format_detail::general;

// Cells are plain UTF-8 text; the non-ASCII symbols used ("±", "Δ", "ρ", "²",
// "⁵") the LaTeX renderer maps to math.
struct Table {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;  ///< printed under the table when not empty
};

constexpr const char* kEpisodeLatencyNote =
    "* no per-frame records: CPU latency p50 / p90 / p99 are medians over episodes of each episode's "
    "p50 / p90 / p99, max the largest episode max; candidates / frame is exact.";

struct Section {
  std::string scene_set;
  Table groups;
  Table causes;
  Table comparisons;
};

// The causes of the failures in a scene set: variants as rows, the causes
// that occur as columns, "count (share of the variant's episodes)".
Table cause_table(const Summary& s, const std::string& set) {
  Table t;
  t.title = "End causes on " + set + " (count, % of episodes)";
  std::vector<EndCause> present;
  for (const EndCause c : kAllEndCauses) {
    if (c == EndCause::kReached) continue;
    for (const auto& g : s.groups)
      if (g.scene_set == set && g.causes[c] > 0) {
        present.push_back(c);
        break;
      }
  }
  t.header = {"variant", "n", "failures"};
  for (const EndCause c : present) t.header.emplace_back(to_string(c));
  for (const auto& g : s.groups) {
    if (g.scene_set != set) continue;
    const std::uint64_t failures = g.n - g.ends.reached;
    const auto cell = [&](std::uint64_t k) {
      return std::to_string(k) + " (" + fixed(g.n ? 100.0 * static_cast<double>(k) / static_cast<double>(g.n) : 0.0, 1) + ")";
    };
    std::vector<std::string> row{g.variant, std::to_string(g.n), cell(failures)};
    for (const EndCause c : present) row.push_back(g.causes[c] ? cell(g.causes[c]) : "");
    t.rows.push_back(std::move(row));
  }
  t.note = "Causes: docs/DESIGN.md, \"End causes\"; \"unknown\" = records written before causes (schema v1).";
  return t;
}

std::string percent_ci(const RateEstimate& r) {
  if (r.n == 0) return "n/a";
  return fixed(100.0 * r.rate, 1) + " [" + fixed(100.0 * r.ci.lo, 1) + ", " + fixed(100.0 * r.ci.hi, 1) + "]";
}

std::string mean_sd(const SampleStats& s, int digits) {
  if (s.n == 0) return "n/a";
  if (s.n == 1) return fixed(s.mean, digits);
  return fixed(s.mean, digits) + " ± " + fixed(s.stddev, digits);
}

std::string latency_ms(const QuantileStats& q) {
  if (q.n == 0) return "n/a";
  return fixed(1e3 * q.p50, 3) + " / " + fixed(1e3 * q.p90, 3) + " / " + fixed(1e3 * q.p99, 3) + " / " +
         fixed(1e3 * q.max, 3);
}

std::string mcnemar_cell(const McNemarResult& m) {
  return std::to_string(m.b) + "/" + std::to_string(m.c) + " (p = " + general(m.p_value, 3) + ")";
}

std::string bootstrap_cell(const BootstrapResult& b, double scale, int digits) {
  if (b.n == 0) return "n/a";
  return fixed(scale * b.estimate, digits) + " [" + fixed(scale * b.ci.lo, digits) + ", " +
         fixed(scale * b.ci.hi, digits) + "] (n = " + std::to_string(b.n) + ")";
}

// "+5 outside-fov, -3 stuck": the end causes whose counts differ between A
// and B over the pairs, largest change first (ties in cause order).
std::string causes_moved(const PairedComparison& c) {
  std::vector<std::pair<long long, std::size_t>> moved;
  for (std::size_t i = 0; i < std::size(kAllEndCauses); ++i) {
    const long long d = static_cast<long long>(c.causes_a.n[i]) - static_cast<long long>(c.causes_b.n[i]);
    if (d != 0 && kAllEndCauses[i] != EndCause::kReached) moved.emplace_back(d, i);
  }
  std::stable_sort(moved.begin(), moved.end(), [](const auto& x, const auto& y) { return std::llabs(x.first) > std::llabs(y.first); });
  std::string out;
  for (const auto& [d, i] : moved) {
    if (!out.empty()) out += ", ";
    if (d > 0) out += '+';
    out += std::to_string(d);
    out += ' ';
    out += to_string(kAllEndCauses[i]);
  }
  return out.empty() ? "none" : out;
}

std::vector<Section> build_sections(const Summary& s) {
  std::vector<Section> out;
  auto section_for = [&](const std::string& set) -> Section& {
    for (auto& sec : out) {
      if (sec.scene_set == set) return sec;
    }
    Section sec;
    sec.scene_set = set;
    sec.groups.title = "Scene set " + set;
    sec.groups.header = {"variant", "n", "success % [95 % CI]", "collision-free % [95 % CI]",
                         "time to goal s", "path length m", "mean speed m/s", "min clearance m (worst)",
                         "max axis speed m/s (worst)", "mean utility", "squared jerk m²/s⁵",
                         "CPU latency ms p50 / p90 / p99 / max", "candidates / frame", "fallback frames"};
    sec.comparisons.title = "Paired comparisons on " + set + " (A - B)";
    sec.comparisons.header = {"A", "B", "pairs", "success b/c (McNemar p)", "collision-free b/c (McNemar p)",
                              "Δ time to goal s [95 % CI]", "Δ CPU latency p50 ms [95 % CI]",
                              "causes moved (A - B)"};
    out.push_back(std::move(sec));
    return out.back();
  };
  for (const auto& g : s.groups) {
    if (g.latency_from_episodes) section_for(g.scene_set).groups.note = kEpisodeLatencyNote;
    section_for(g.scene_set).groups.rows.push_back(
        {g.variant, std::to_string(g.n), percent_ci(g.success), percent_ci(g.collision_free),
         mean_sd(g.time_to_goal_s, 2), mean_sd(g.path_length_m, 2), mean_sd(g.mean_speed_mps, 2),
         mean_sd(g.min_clearance_m, 2) + (g.min_clearance_m.n ? " (" + fixed(g.min_clearance_m.min, 2) + ")" : ""),
         mean_sd(g.max_axis_speed_mps, 2) +
             (g.max_axis_speed_mps.n ? " (" + fixed(g.max_axis_speed_mps.max, 2) + ")" : ""),
         g.mean_utility.n ? general(g.mean_utility.mean, 4) : "n/a",
         g.squared_jerk_integral.n ? general(g.squared_jerk_integral.mean, 4) : "n/a",
         latency_ms(g.latency_cpu_s) + (g.latency_from_episodes && g.latency_cpu_s.n ? " *" : ""),
         g.candidates_per_frame.n ? fixed(g.candidates_per_frame.mean, 1) : "n/a",
         std::to_string(g.frames_without_trajectory) + " / " + std::to_string(g.frames_planned)});
  }
  // Error episodes (not results, outside every rate) get a column where any occur.
  for (Section& sec : out) {
    bool any = false;
    for (const auto& g : s.groups) any = any || (g.scene_set == sec.scene_set && g.ends.error > 0);
    if (!any) continue;
    sec.groups.header.insert(sec.groups.header.begin() + 2, "errors (not in rates)");
    std::size_t row = 0;
    for (const auto& g : s.groups) {
      if (g.scene_set != sec.scene_set) continue;
      auto& cells = sec.groups.rows[row++];
      cells.insert(cells.begin() + 2, std::to_string(g.ends.error));
    }
    const std::string note = "Error episodes ended in an exception (see end_message in episodes.jsonl); "
                             "they are no result and count in no rate: resume the run to retry them.";
    sec.groups.note = sec.groups.note.empty() ? note : note + " " + sec.groups.note;
  }
  for (Section& sec : out) sec.causes = cause_table(s, sec.scene_set);
  for (const auto& c : s.comparisons) {
    section_for(c.scene_set).comparisons.rows.push_back(
        {c.variant_a, c.variant_b, std::to_string(c.n_pairs), mcnemar_cell(c.success),
         mcnemar_cell(c.collision_free), bootstrap_cell(c.time_to_goal_diff_s, 1.0, 2),
         bootstrap_cell(c.latency_p50_diff_s, 1e3, 3), causes_moved(c)});
  }
  return out;
}

// The difficulty tables (difficulty_summary.hpp): the metric per scene set,
// and success per tercile with the rank correlation per variant.
std::vector<Table> difficulty_tables(const DifficultySummary& d) {
  const std::string harder = d.higher_is_harder ? "higher" : "lower";
  Table sets;
  sets.title = "Scene difficulty by scene set (" + d.metric + ", from scenes.jsonl)";
  sets.header = {"scene set", "scenes", d.metric + " mean ± sd", d.metric + " min .. max", "density trees/m²"};
  for (const SceneSetDifficulty& s : d.sets)
    sets.rows.push_back({s.scene_set, std::to_string(s.scenes), mean_sd(s.metric, 3),
                         s.metric.n ? fixed(s.metric.min, 3) + " .. " + fixed(s.metric.max, 3) : "n/a",
                         s.density.n ? fixed(s.density.mean, 3) : "n/a"});
  sets.note = "`rappids-bench difficulty RUN_DIR` wrote scenes.jsonl; definitions: docs/DESIGN.md \"Scene difficulty\" (" +
              d.metric + ": " + harder + " is harder).";

  Table terciles;
  terciles.title = "Success by difficulty tercile of " + d.metric + " (all scene sets)";
  terciles.header = {"variant"};
  static constexpr const char* kNames[3] = {"easiest third", "middle third", "hardest third"};
  for (std::size_t t = 0; t < 3; ++t) {
    const DifficultyTercile& q = d.terciles[t];
    std::string h = std::string(kNames[t]) + ": " + std::to_string(q.scenes) + " scenes";
    if (q.scenes) h += ", " + fixed(q.metric_min, 3) + " .. " + fixed(q.metric_max, 3);
    terciles.header.push_back(h + ", success % [95 % CI]");
  }
  terciles.header.emplace_back("Spearman ρ (scenes)");
  for (const VariantDifficulty& v : d.variants) {
    std::vector<std::string> row{v.variant};
    for (const RateEstimate& r : v.success) row.push_back(percent_ci(r));
    row.push_back(std::isnan(v.spearman) ? "n/a (" + std::to_string(v.scenes) + ")"
                                         : fixed(v.spearman, 3) + " (" + std::to_string(v.scenes) + ")");
    terciles.rows.push_back(std::move(row));
  }
  terciles.note = "The run's scenes ranked by " + d.metric + " (" + harder +
                  " is harder; ties by scene set and seed) and cut into thirds; success over each third's "
                  "episodes. ρ: Spearman's rank correlation of " + d.metric +
                  " with the variant's per-scene success rate (scripts/difficulty_report.py gives every metric).";
  if (d.scenes_without_line || d.scenes_without_value)
    terciles.note += " Left out: " + std::to_string(d.scenes_without_line) + " of " + std::to_string(d.scenes) +
                     " scenes without a line in scenes.jsonl, " + std::to_string(d.scenes_without_value) +
                     " whose " + d.metric + " is null.";
  return {sets, terciles};
}

// ---- Markdown --------------------------------------------------------------

std::string md_cell(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += "\\|";
    else if (ch == '\n' || ch == '\r') out.push_back(' ');
    else out.push_back(ch);
  }
  return out;
}

void md_table(std::string& out, const Table& t) {
  out += "### ";
  out += md_cell(t.title);
  out += "\n\n|";
  for (const auto& h : t.header) {
    out += ' ';
    out += md_cell(h);
    out += " |";
  }
  out += "\n|";
  for (std::size_t i = 0; i < t.header.size(); ++i) out += i == 0 ? " :--- |" : " ---: |";
  out += "\n";
  for (const auto& row : t.rows) {
    out += "|";
    for (const auto& c : row) {
      out += ' ';
      out += md_cell(c);
      out += " |";
    }
    out += "\n";
  }
  out += "\n";
  if (!t.note.empty()) out += md_cell(t.note) + "\n\n";
}

// ---- LaTeX -----------------------------------------------------------------

std::string tex_escape(const std::string& s) {
  static constexpr std::pair<std::string_view, std::string_view> kSymbols[] = {
      {"±", "$\\pm$"}, {"Δ", "$\\Delta$"}, {"ρ", "$\\rho$"}, {"²", "$^2$"}, {"⁵", "$^5$"}};
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    bool replaced = false;
    for (const auto& [utf8, tex] : kSymbols) {
      if (s.compare(i, utf8.size(), utf8) == 0) {
        out += tex;
        i += utf8.size();
        replaced = true;
        break;
      }
    }
    if (replaced) continue;
    const char ch = s[i++];
    switch (ch) {
      case '\\': out += "\\textbackslash{}"; break;
      case '&': case '%': case '$': case '#': case '_': case '{': case '}':
        out.push_back('\\');
        out.push_back(ch);
        break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\n': case '\r': out.push_back(' '); break;
      default: out.push_back(ch);
    }
  }
  return out;
}

void tex_table(std::string& out, const Table& t) {
  out += "% " + tex_escape(t.title) + "\n\\begin{tabular}{l";
  for (std::size_t i = 1; i < t.header.size(); ++i) out += "r";
  out += "}\n\\hline\n";
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i) out += " & ";
      out += tex_escape(cells[i]);
    }
    out += " \\\\\n";
  };
  line(t.header);
  out += "\\hline\n";
  for (const auto& row : t.rows) line(row);
  out += "\\hline\n\\end{tabular}\n\n";
  if (!t.note.empty()) out += "{\\footnotesize " + tex_escape(t.note) + "}\n\n";
}

}  // namespace

std::string tables_markdown(const Summary& summary, const nlohmann::json& provenance,
                            const DifficultySummary* difficulty) {
  std::string out = "<!--\nprovenance:\n" + format_detail::provenance_text(provenance) + "\n-->\n\n";
  for (const auto& sec : build_sections(summary)) {
    md_table(out, sec.groups);
    if (sec.causes.header.size() > 3) md_table(out, sec.causes);
    if (!sec.comparisons.rows.empty()) md_table(out, sec.comparisons);
  }
  if (difficulty)
    for (const Table& t : difficulty_tables(*difficulty)) md_table(out, t);
  return out;
}

std::string tables_latex(const Summary& summary, const nlohmann::json& provenance,
                         const DifficultySummary* difficulty) {
  std::string out = format_detail::prefix_lines("provenance: " + format_detail::provenance_text(provenance), "% ");
  out += "\n";
  for (const auto& sec : build_sections(summary)) {
    tex_table(out, sec.groups);
    if (sec.causes.header.size() > 3) tex_table(out, sec.causes);
    if (!sec.comparisons.rows.empty()) tex_table(out, sec.comparisons);
  }
  if (difficulty)
    for (const Table& t : difficulty_tables(*difficulty)) tex_table(out, t);
  return out;
}

}  // namespace rappids
