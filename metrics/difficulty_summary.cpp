#include "metrics/difficulty_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <stdexcept>
#include <utility>

#include "metrics/statistics.hpp"

namespace rappids {
namespace {

using SceneKey = std::pair<std::string, std::uint64_t>;

SampleStats stats_of(const std::vector<double>& xs) {
  SampleStats s;
  s.n = xs.size();
  if (xs.empty()) return s;
  s.mean = mean(xs);
  s.stddev = xs.size() > 1 ? stddev(xs) : 0.0;
  s.min = *std::min_element(xs.begin(), xs.end());
  s.max = *std::max_element(xs.begin(), xs.end());
  return s;
}

RateEstimate rate_of(std::uint64_t k, std::uint64_t n) {
  RateEstimate r;
  r.k = k;
  r.n = n;
  if (n > 0) {
    r.rate = static_cast<double>(k) / static_cast<double>(n);
    r.ci = wilson_interval(k, n);
  }
  return r;
}

/// Average ranks (1-based) of xs, ties sharing the mean of their ranks.
std::vector<double> average_ranks(const std::vector<double>& xs) {
  std::vector<std::size_t> order(xs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
  std::vector<double> ranks(xs.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && xs[order[j + 1]] == xs[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = r;
    i = j + 1;
  }
  return ranks;
}

std::runtime_error line_error(const std::filesystem::path& path, std::size_t line, const std::string& what) {
  return std::runtime_error(path.string() + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

double spearman_rho(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("spearman_rho: x and y differ in length");
  const std::size_t n = x.size();
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> rx = average_ranks(x), ry = average_ranks(y);
  const double mx = mean(rx), my = mean(ry);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return sxy / std::sqrt(sxx * syy);
}

std::vector<SceneDifficultyLine> read_scene_difficulty(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::vector<SceneDifficultyLine> out;
  std::set<SceneKey> seen;
  std::string text;
  for (std::size_t number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
      throw line_error(path, number, std::string("not JSON: ") + e.what());
    }
    if (!j.is_object() || j.value("schema", std::string()) != kSceneDifficultySchema)
      throw line_error(path, number, "not a " + std::string(kSceneDifficultySchema) + " line");
    SceneDifficultyLine l;
    try {
      l.scene_set = j.at("scene_set").get<std::string>();
      l.scene_seed = j.at("scene_seed").get<std::uint64_t>();
      if (j.contains("density") && !j["density"].is_null()) l.density = j["density"].get<double>();
      for (const auto& [k, v] : j.at("metrics").items()) {
        if (v.is_null()) l.metrics[k] = std::nullopt;
        else if (v.is_number()) l.metrics[k] = v.get<double>();
        else if (v.is_boolean()) l.metrics[k] = v.get<bool>() ? 1.0 : 0.0;  // path_found
        else throw std::runtime_error("metric '" + k + "' is not a number or null");
      }
    } catch (const std::exception& e) {
      throw line_error(path, number, std::string("bad field: ") + e.what());
    }
    if (!seen.insert({l.scene_set, l.scene_seed}).second)
      throw line_error(path, number, "scene " + l.scene_set + "/s" + std::to_string(l.scene_seed) + " given twice");
    out.push_back(std::move(l));
  }
  return out;
}

DifficultySummary summarize_difficulty(const std::vector<EpisodeRecord>& episodes,
                                       const std::vector<SceneDifficultyLine>& lines,
                                       const DifficultySummaryOptions& options) {
  std::map<SceneKey, const SceneDifficultyLine*> by_scene;
  std::set<std::string> names;
  bool any = false;
  for (const auto& l : lines) {
    by_scene[{l.scene_set, l.scene_seed}] = &l;
    for (const auto& [k, v] : l.metrics) names.insert(k);
    any = any || l.metrics.count(options.metric) > 0;
  }
  if (!any) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("scene difficulty: no line has the metric '" + options.metric + "' (they have " +
                                (list.empty() ? std::string("none") : list) + ")");
  }
  DifficultySummary s;
  s.metric = options.metric;
  s.higher_is_harder = options.higher_is_harder;

  // Scenes and variants in first-appearance order; per (variant, scene) reached / results.
  std::vector<SceneKey> scenes;
  std::map<SceneKey, std::size_t> scene_index;
  std::vector<std::string> variants, set_names;
  std::map<std::pair<std::string, SceneKey>, std::pair<std::uint64_t, std::uint64_t>> outcome;
  for (const EpisodeRecord& e : episodes) {
    if (e.end == EpisodeEnd::kError) continue;
    const SceneKey key{e.scene_set, e.scene_seed};
    if (scene_index.emplace(key, scenes.size()).second) scenes.push_back(key);
    if (std::find(variants.begin(), variants.end(), e.variant) == variants.end()) variants.push_back(e.variant);
    if (std::find(set_names.begin(), set_names.end(), e.scene_set) == set_names.end()) set_names.push_back(e.scene_set);
    auto& o = outcome[{e.variant, key}];
    o.first += e.end == EpisodeEnd::kReached;
    ++o.second;
  }
  s.scenes = scenes.size();

  // The metric per scene (NaN: no line or a null value).
  std::vector<double> value(scenes.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const auto it = by_scene.find(scenes[i]);
    if (it == by_scene.end()) {
      ++s.scenes_without_line;
      continue;
    }
    const auto m = it->second->metrics.find(options.metric);
    if (m == it->second->metrics.end() || !m->second) {
      ++s.scenes_without_value;
      continue;
    }
    value[i] = *m->second;
  }
  for (const std::string& set : set_names) {
    SceneSetDifficulty d;
    d.scene_set = set;
    std::vector<double> metric, density;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      if (scenes[i].first != set) continue;
      ++d.scenes;
      if (!std::isnan(value[i])) metric.push_back(value[i]);
      const auto it = by_scene.find(scenes[i]);
      if (it != by_scene.end() && it->second->density) density.push_back(*it->second->density);
    }
    d.metric = stats_of(metric);
    d.density = stats_of(density);
    s.sets.push_back(std::move(d));
  }

  // Easiest first: by hardness, ties by (scene set, seed); cut into thirds.
  std::vector<std::size_t> ranked;
  for (std::size_t i = 0; i < scenes.size(); ++i)
    if (!std::isnan(value[i])) ranked.push_back(i);
  std::sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
    const double ha = options.higher_is_harder ? value[a] : -value[a];
    const double hb = options.higher_is_harder ? value[b] : -value[b];
    if (ha != hb) return ha < hb;
    return scenes[a] < scenes[b];
  });
  std::vector<int> tercile(scenes.size(), -1);
  const std::size_t n = ranked.size();
  for (std::size_t r = 0; r < n; ++r) {
    const int t = static_cast<int>(3 * r / n);  // sizes differ by at most one
    tercile[ranked[r]] = t;
    DifficultyTercile& d = s.terciles[static_cast<std::size_t>(t)];
    ++d.scenes;
    const double v = value[ranked[r]];
    d.metric_min = d.scenes == 1 ? v : std::min(d.metric_min, v);
    d.metric_max = d.scenes == 1 ? v : std::max(d.metric_max, v);
  }

  for (const std::string& variant : variants) {
    VariantDifficulty vd;
    vd.variant = variant;
    std::array<std::uint64_t, 3> k{}, total{};
    std::vector<double> x, y;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      const auto it = outcome.find({variant, scenes[i]});
      if (it == outcome.end() || tercile[i] < 0) continue;
      const auto [reached, results] = it->second;
      k[static_cast<std::size_t>(tercile[i])] += reached;
      total[static_cast<std::size_t>(tercile[i])] += results;
      x.push_back(value[i]);
      y.push_back(static_cast<double>(reached) / static_cast<double>(results));
    }
    for (std::size_t t = 0; t < 3; ++t) vd.success[t] = rate_of(k[t], total[t]);
    vd.scenes = x.size();
    vd.spearman = spearman_rho(x, y);
    s.variants.push_back(std::move(vd));
  }
  return s;
}

}  // namespace rappids
