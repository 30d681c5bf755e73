#pragma once
// Scene difficulty beside the success rates: the lines `rappids-bench
// difficulty` writes (RUN_DIR/scenes.jsonl, schema
// rappids-bench.scene-difficulty.v1) joined with a run's records by (scene
// set, scene seed), for the tables (report_tables.cpp). Only JSON and the
// records: no scene is built here (the metrics themselves are in
// metrics/difficulty/, from ground truth).
//
// What a reader gets, for one metric (default view_best_depth, the best
// predictor of the paper planner's per-scene success in results/difficulty):
//  - per scene set: its scenes' mean +- sd and range of the metric, and its
//    mean density (forest sets);
//  - the run's scenes ranked from easiest to hardest by the metric and cut
//    into three terciles of (as nearly as possible) equal scene counts,
//    ties broken by (scene set, scene seed) so the cut is deterministic;
//    per variant its success rate (Wilson 95 %) in each tercile's episodes;
//  - per variant, Spearman's rank correlation (average ranks for ties) of
//    the metric with the per-scene success rate over the scenes with a
//    value, as scripts/difficulty_report.py computes it with scipy.
// Error episodes count in nothing (as in every rate); scenes without a
// line, or whose metric is null (e.g. tortuosity without a path), are
// counted apart and left out of terciles and correlations.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/records.hpp"
#include "metrics/summary.hpp"

namespace rappids {

inline constexpr std::string_view kSceneDifficultySchema = "rappids-bench.scene-difficulty.v1";

/// One line of scenes.jsonl.
struct SceneDifficultyLine {
  std::string scene_set;
  std::uint64_t scene_seed = 0;
  std::optional<double> density;                          ///< null for a mesh scene set
  std::map<std::string, std::optional<double>> metrics;  ///< null kept as empty; true/false as 1/0
};

/// Reads a scenes.jsonl file. Throws std::runtime_error naming the file and
/// line for an unreadable file, malformed JSON, another schema, a missing or
/// mistyped field, and a (scene set, scene seed) given twice.
std::vector<SceneDifficultyLine> read_scene_difficulty(const std::filesystem::path& path);

struct DifficultySummaryOptions {
  std::string metric = "view_best_depth";  ///< a key of the lines' "metrics"
  bool higher_is_harder = false;           ///< view_best_depth: lower = harder
};

struct SceneSetDifficulty {
  std::string scene_set;
  std::uint64_t scenes = 0;    ///< scenes of the set in the records
  SampleStats metric;          ///< over its scenes with a value
  SampleStats density;         ///< over its scenes with a density (forest sets)
};

struct DifficultyTercile {
  std::uint64_t scenes = 0;
  double metric_min = std::numeric_limits<double>::quiet_NaN();  ///< range of the metric in the tercile
  double metric_max = std::numeric_limits<double>::quiet_NaN();
};

struct VariantDifficulty {
  std::string variant;
  std::array<RateEstimate, 3> success;  ///< easy, middle, hard tercile
  double spearman = std::numeric_limits<double>::quiet_NaN();  ///< NaN with < 3 scenes or a constant side
  std::uint64_t scenes = 0;             ///< scenes in the correlation
};

struct DifficultySummary {
  std::string metric;
  bool higher_is_harder = false;
  std::uint64_t scenes = 0;             ///< distinct (scene set, scene seed) of the non-error records
  std::uint64_t scenes_without_line = 0;
  std::uint64_t scenes_without_value = 0;  ///< a line, but the metric is null
  std::vector<SceneSetDifficulty> sets;     ///< in the records' first-appearance order
  std::array<DifficultyTercile, 3> terciles;  ///< easy, middle, hard
  std::vector<VariantDifficulty> variants;  ///< in the records' first-appearance order
};

/// The join. Throws std::invalid_argument if no line has the metric at all
/// (a misspelt name: the message lists the metrics the lines have).
DifficultySummary summarize_difficulty(const std::vector<EpisodeRecord>& episodes,
                                       const std::vector<SceneDifficultyLine>& lines,
                                       const DifficultySummaryOptions& options = {});

/// Spearman's rho of x and y (equal lengths): Pearson's r of their average
/// ranks; NaN for fewer than 3 pairs or when either side is constant.
double spearman_rho(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace rappids
