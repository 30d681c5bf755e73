#pragma once
// What `rappids-bench replay` needs besides running episodes: choosing a
// spread-out sample of a suite's episodes, reading a run directory's
// records (plain or gzipped), and locating the first difference between two
// JSON documents (records, resolved suites).
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/suite.hpp"

namespace rappids {

/// `n` distinct episodes of `suite`, spread over its scene sets, scene seeds
/// and variants, in suite order. Rule (deterministic; depends only on the
/// suite's structure): in suite order the episodes form I = count / V
/// instances (scene set, scene seed, episode), each flown by all V variants.
/// Sample j = 0 .. n-1 is instance floor((2j + 1) I / (2n)) - the middle of
/// the j-th of n equal strata, so scene sets get samples in proportion to
/// their instances - flown by variant j mod V (so n >= V covers every
/// variant). The samples are distinct for every n <= count: an instance
/// receives at most ceil(n / I) <= V consecutive j. Throws
/// std::invalid_argument unless 1 <= n <= suite.episode_count().
std::vector<SuiteEpisode> sample_suite_episodes(const Suite& suite, std::size_t n);

/// "<set>/s<seed>/e<episode>/<variant>" with every '/' replaced by "__": the
/// file stem replay writes an episode under.
std::string episode_file_stem(const std::string& key);

/// Where two JSON values first differ: a JSON pointer ("" is the root) and
/// the two values there (nullopt: absent on that side). Objects are walked
/// in key order, arrays by index (a longer array differs at the first extra
/// index). Numbers compare by value (2 == 2.0).
struct JsonDifference {
  std::string path;
  std::optional<nlohmann::json> a, b;
};
std::optional<JsonDifference> first_difference(const nlohmann::json& a, const nlohmann::json& b);

/// A value for a one-line message: compact JSON, cut to `max_chars` with
/// "..." (or "(absent)").
std::string short_json(const std::optional<nlohmann::json>& value, std::size_t max_chars = 160);

/// Where a run's resolved suite (run.json "suite") differs from `suite_json`
/// (Suite::to_json()), ignoring "source" (the path the suite file was given
/// by, which differs between checkouts and working directories).
std::optional<JsonDifference> suite_difference(const nlohmann::json& recorded_suite, const nlohmann::json& suite_json);

/// The records of `keys` in a run directory (key -> record; keys without a
/// record are absent): DIR/episodes.jsonl, or if only that exists
/// DIR/episodes.jsonl.gz, read by for_each_record_line with `keys` (only
/// those lines are parsed: a paper-size run holds gigabytes of frames; the
/// first record of a key counts; a torn last line is ignored). Throws
/// std::runtime_error naming the directory if it holds neither file, or
/// naming the file (and line) if it cannot be read, a wanted line is
/// malformed, or a non-blank line holds no "key" (not a run's records).
std::map<std::string, nlohmann::json> read_run_records(const std::filesystem::path& run_dir,
                                                       const std::set<std::string>& keys);

}  // namespace rappids
