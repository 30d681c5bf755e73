#pragma once
// Reports of a Summary: summary.json, summary.csv, tables.md, tables.tex.
// Each carries the caller's provenance (git commit, compiler, host, seeds,
// configuration...) — as a "provenance" member in JSON and as a comment
// header in the others ("# " lines in CSV, an HTML comment in Markdown,
// "% " lines in LaTeX). Output is a pure function of (summary, provenance):
// the same input gives the same bytes.
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "metrics/difficulty_summary.hpp"
#include "metrics/summary.hpp"

namespace rappids {

/// Schema tag of summary.json.
inline constexpr std::string_view kSummarySchema = "rappids-bench.summary.v1";

/// {"schema", "provenance", "groups": [...], "comparisons": [...]}; NaN -> null.
nlohmann::json summary_to_json(const Summary& summary, const nlohmann::json& provenance);

/// One row per (scene_set, variant) with every GroupSummary field flattened
/// into columns (header row after the "# " provenance lines; read with
/// pandas.read_csv(path, comment="#")). NaN is an empty cell.
std::string summary_csv(const Summary& summary, const nlohmann::json& provenance);

/// Markdown: per scene set, one table with variants as rows and the metrics
/// (rates with Wilson 95 % intervals, means +- sd, latency quantiles) as
/// columns, followed by the paired comparisons of that scene set. With a
/// `difficulty` summary (difficulty_summary.hpp: the run's scenes.jsonl),
/// two tables follow at the end: the metric per scene set, and each
/// variant's success per difficulty tercile with its rank correlation;
/// without one the text is what it was before difficulty existed.
std::string tables_markdown(const Summary& summary, const nlohmann::json& provenance,
                            const DifficultySummary* difficulty = nullptr);

/// LaTeX: the same tables as tabular environments (no extra packages needed).
std::string tables_latex(const Summary& summary, const nlohmann::json& provenance,
                         const DifficultySummary* difficulty = nullptr);

/// Writes summary.json, summary.csv, tables.md and tables.tex into `dir`
/// (created if missing). Each file goes to "<name>.tmp" first and is renamed
/// into place, so an existing report is never left half-written. Throws
/// std::runtime_error naming the file on failure. `difficulty` goes into
/// the two tables files only.
void write_reports(const std::filesystem::path& dir, const Summary& summary, const nlohmann::json& provenance,
                   const DifficultySummary* difficulty = nullptr);

}  // namespace rappids
