#include "bench/harness/gallery_selection.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

namespace rappids {
namespace {

std::string string_field(const nlohmann::json& r, const char* field) {
  const auto it = r.find(field);
  if (it == r.end() || !it->is_string())
    throw std::invalid_argument(std::string("gallery: an episode record without a string \"") + field + "\"" +
                                (r.contains("key") && r["key"].is_string() ? " (key " + r["key"].get<std::string>() + ")" : ""));
  return it->get<std::string>();
}

}  // namespace

std::vector<GalleryCell> select_gallery_episodes(const std::vector<nlohmann::json>& records, std::size_t per_cause) {
  if (per_cause < 1) throw std::invalid_argument("gallery: per_cause must be >= 1, got " + std::to_string(per_cause));
  using CellKey = std::tuple<std::string, std::string, std::string>;
  std::map<CellKey, std::vector<std::pair<double, std::string>>> cells;
  for (const nlohmann::json& r : records) {
    const std::string key = string_field(r, "key"), variant = string_field(r, "variant"), end = string_field(r, "end");
    if (end == "reached" || end == "error") continue;
    const std::string cause = r.contains("cause") && r["cause"].is_string() ? r["cause"].get<std::string>() : "unknown";
    const auto t = r.find("end_time_s");
    const double end_time = t != r.end() && t->is_number() ? t->get<double>() : -std::numeric_limits<double>::infinity();
    cells[{variant, end, cause}].emplace_back(end_time, key);
  }
  std::vector<GalleryCell> out;
  for (auto& [k, episodes] : cells) {
    std::sort(episodes.begin(), episodes.end());
    GalleryCell c{std::get<0>(k), std::get<1>(k), std::get<2>(k), episodes.size(), {}};
    const auto n = static_cast<long long>(episodes.size()), m = (n - 1) / 2;
    for (long long step = 0; static_cast<std::size_t>(c.keys.size()) < std::min<std::size_t>(per_cause, episodes.size());
         ++step) {
      // step 0 -> m, 1 -> m + 1, 2 -> m - 1, 3 -> m + 2, ...
      const long long i = step % 2 == 1 ? m + (step + 1) / 2 : m - step / 2;
      if (i >= 0 && i < n) c.keys.push_back(episodes[static_cast<std::size_t>(i)].second);
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace rappids
