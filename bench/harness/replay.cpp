#include "bench/harness/replay.hpp"

#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <string_view>
#include <stdexcept>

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

// Calls f(line, line number) for every '\n'-terminated line of a plain or
// gzip file, reading it in chunks (run files can be far larger than memory
// wants to hold). An unterminated last line is a torn write: skipped.
template <class F>
void for_each_line(const fs::path& path, bool gzip, F&& f) {
  gzFile gz = nullptr;
  std::ifstream plain;
  if (gzip) {
    gz = gzopen(path.c_str(), "rb");
    if (!gz) throw std::runtime_error("cannot open '" + path.string() + "'");
  } else {
    plain.open(path, std::ios::binary);
    if (!plain) throw std::runtime_error("cannot open '" + path.string() + "'");
  }
  const auto close = [&] {
    const int status = gz ? gzclose(gz) : Z_OK;
    gz = nullptr;
    return status;
  };
  try {
    std::vector<char> buf(1 << 16);
    std::string pending;
    std::size_t line_no = 0;
    while (true) {
      std::size_t got = 0;
      if (gz) {
        const int n = gzread(gz, buf.data(), static_cast<unsigned>(buf.size()));
        if (n < 0) {
          int err = Z_OK;
          throw std::runtime_error("cannot decompress '" + path.string() + "': " + gzerror(gz, &err));
        }
        got = static_cast<std::size_t>(n);
      } else {
        plain.read(buf.data(), static_cast<std::streamsize>(buf.size()));
        if (plain.bad()) throw std::runtime_error("cannot read '" + path.string() + "'");
        got = static_cast<std::size_t>(plain.gcount());
      }
      if (got == 0) break;
      const std::size_t scanned = pending.size();  // holds no '\n'
      pending.append(buf.data(), got);
      std::size_t begin = 0;
      for (std::size_t end = scanned; (end = pending.find('\n', end)) != std::string::npos; begin = ++end)
        f(std::string_view(pending).substr(begin, end - begin), ++line_no);
      pending.erase(0, begin);
    }
  } catch (...) {
    close();
    throw;
  }
  if (close() != Z_OK) throw std::runtime_error("cannot decompress '" + path.string() + "' (truncated?)");
}

// The "key" of a compact record line without parsing it: keys hold no '"'
// or '\\', and inside JSON strings every '"' is escaped, so the first
// `"key":"` is the record's own key (nested objects have none).
std::string_view line_key(std::string_view line) {
  constexpr std::string_view kTag = "\"key\":\"";
  const std::size_t at = line.find(kTag);
  if (at == std::string_view::npos) return {};
  const std::size_t begin = at + kTag.size(), end = line.find('"', begin);
  return end == std::string_view::npos ? std::string_view() : line.substr(begin, end - begin);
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
  const fs::path& path = gzip ? gz : plain;
  std::map<std::string, nlohmann::json> out;
  for_each_line(path, gzip, [&](std::string_view line, std::size_t line_no) {
    const std::string key(line_key(line));
    if (key.empty() && line.find_first_not_of(" \t\r") != std::string_view::npos)
      throw std::runtime_error(path.string() + ":" + std::to_string(line_no) +
                               ": not an episode record (no \"key\"; is this a rappids-bench run directory?)");
    if (!keys.count(key) || out.count(key)) return;  // the first record of a key counts
    nlohmann::json r;
    try {
      r = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": malformed record: " + e.what());
    }
    if (r.is_object() && r.value("key", "") == key) out.emplace(key, std::move(r));
  });
  return out;
}

}  // namespace rappids
