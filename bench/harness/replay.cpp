#include "bench/harness/replay.hpp"

#include <algorithm>
#include <stdexcept>

#include "metrics/record_lines.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;

// A JSON pointer's reference token (RFC 6901 escapes).
std::string pointer_token(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::optional<JsonDifference> difference_at(const nlohmann::json& a, const nlohmann::json& b,
                                            const std::string& path) {
  if (a.is_object() && b.is_object()) {
    auto ia = a.begin();
    auto ib = b.begin();
    while (ia != a.end() || ib != b.end()) {  // both iterate in sorted key order
      if (ib == b.end() || (ia != a.end() && ia.key() < ib.key()))
        return JsonDifference{path + "/" + pointer_token(ia.key()), *ia, std::nullopt};
      if (ia == a.end() || ib.key() < ia.key())
        return JsonDifference{path + "/" + pointer_token(ib.key()), std::nullopt, *ib};
      if (auto d = difference_at(*ia, *ib, path + "/" + pointer_token(ia.key()))) return d;
      ++ia;
      ++ib;
    }
    return std::nullopt;
  }
  if (a.is_array() && b.is_array()) {
    const std::size_t n = std::min(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i)
      if (auto d = difference_at(a[i], b[i], path + "/" + std::to_string(i))) return d;
    if (a.size() > n) return JsonDifference{path + "/" + std::to_string(n), a[n], std::nullopt};
    if (b.size() > n) return JsonDifference{path + "/" + std::to_string(n), std::nullopt, b[n]};
    return std::nullopt;
  }
  if (a != b) return JsonDifference{path, a, b};
  return std::nullopt;
}

}  // namespace

std::vector<SuiteEpisode> sample_suite_episodes(const Suite& suite, std::size_t n) {
  const std::vector<SuiteEpisode> all = suite.episodes();
  if (n < 1 || n > all.size())
    throw std::invalid_argument("sample size must be in [1, " + std::to_string(all.size()) +
                                "] (the episodes of suite '" + suite.name + "'), got " + std::to_string(n));
  // Suite order runs the variants innermost: episode instance * V + v.
  const std::size_t variants = suite.variants.size(), instances = all.size() / variants;
  std::vector<std::size_t> chosen;
  for (std::size_t j = 0; j < n; ++j) chosen.push_back((2 * j + 1) * instances / (2 * n) * variants + j % variants);
  // Distinct: an instance gets at most ceil(n / instances) <= V consecutive j, so distinct j mod V.
  std::sort(chosen.begin(), chosen.end());
  std::vector<SuiteEpisode> out;
  out.reserve(n);
  for (const std::size_t i : chosen) out.push_back(all[i]);
  return out;
}

std::string episode_file_stem(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '/') out += "__";
    else out += c;
  }
  return out;
}

std::optional<JsonDifference> first_difference(const nlohmann::json& a, const nlohmann::json& b) {
  return difference_at(a, b, "");
}

std::string short_json(const std::optional<nlohmann::json>& value, std::size_t max_chars) {
  if (!value) return "(absent)";
  std::string s = value->dump();
  if (s.size() > max_chars) s = s.substr(0, max_chars) + "...";
  return s;
}

std::optional<JsonDifference> suite_difference(const nlohmann::json& recorded_suite,
                                               const nlohmann::json& suite_json) {
  nlohmann::json a = recorded_suite, b = suite_json;
  if (a.is_object()) a.erase("source");
  if (b.is_object()) b.erase("source");
  return first_difference(a, b);
}

std::map<std::string, nlohmann::json> read_run_records(const fs::path& run_dir, const std::set<std::string>& keys) {
  const fs::path plain = run_dir / "episodes.jsonl", gz = run_dir / "episodes.jsonl.gz";
  const bool gzip = !fs::exists(plain);
  if (gzip && !fs::exists(gz))
    throw std::runtime_error(run_dir.string() + " holds neither episodes.jsonl nor episodes.jsonl.gz");
  RecordLinesOptions options;
  options.keys = keys;
  std::map<std::string, nlohmann::json> out;
  for_each_record_line(gzip ? gz : plain, options, [&](nlohmann::json&& record, std::size_t) {
    std::string key = record.at("key").get<std::string>();
    out.emplace(std::move(key), std::move(record));
  });
  return out;
}

}  // namespace rappids
