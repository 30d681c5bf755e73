// Suite: enumeration of episodes, seeds, configurations, validation, JSON.
// (Parsing YAML into a Suite is in suite_parser.cpp.)
#include "bench/harness/suite.hpp"

#include <limits>
#include <set>
#include <stdexcept>

#include "bench/harness/config_json.hpp"
#include "scenes/check.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec_json.hpp"
#include "scenes/random.hpp"

namespace rappids {

std::string episode_key(const std::string& scene_set, std::uint64_t scene_seed, std::uint64_t episode,
                        const std::string& variant) {
  return scene_set + "/s" + std::to_string(scene_seed) + "/e" + std::to_string(episode) + "/" + variant;
}
namespace {

const SuiteSceneSet& set_at(const Suite& s, std::size_t i) {
  if (i >= s.scene_sets.size())
    throw std::out_of_range("Suite '" + s.name + "': scene set index " + std::to_string(i) + " >= " +
                            std::to_string(s.scene_sets.size()));
  return s.scene_sets[i];
}

const VariantSpec& variant_at(const Suite& s, std::size_t i) {
  if (i >= s.variants.size())
    throw std::out_of_range("Suite '" + s.name + "': variant index " + std::to_string(i) + " >= " +
                            std::to_string(s.variants.size()));
  return s.variants[i];
}

// Runs f and prefixes any std::invalid_argument it throws.
template <class F>
void with_context(const std::string& context, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(context + ": " + e.what());
  }
}

}  // namespace

bool is_valid_suite_name(std::string_view name) {
  auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); };
  if (name.empty() || !alnum(name[0])) return false;
  for (const char c : name)
    if (!(alnum(c) || c == '_' || c == '.' || c == '+' || c == '-')) return false;
  return true;
}

std::size_t Suite::episode_count() const {
  // Saturating, so that a huge suite reports "too many" instead of wrapping.
  constexpr std::uint64_t kCap = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t per_variant = 0;
  for (const SuiteSceneSet& s : scene_sets) {
    const std::uint64_t n =
        (s.episodes_per_scene != 0 && s.seeds > kCap / s.episodes_per_scene) ? kCap : s.seeds * s.episodes_per_scene;
    per_variant = n > kCap - per_variant ? kCap : per_variant + n;
  }
  const std::uint64_t v = variants.size();
  const std::uint64_t total = (v != 0 && per_variant > kCap / v) ? kCap : per_variant * v;
  return total > std::numeric_limits<std::size_t>::max() ? std::numeric_limits<std::size_t>::max()
                                                          : static_cast<std::size_t>(total);
}

std::uint64_t Suite::episode_seed(std::size_t scene_set_index, std::uint64_t scene_seed, std::uint64_t episode) const {
  return derive_seed({seed, fnv1a64(set_at(*this, scene_set_index).seed_source()), scene_seed, episode});
}

std::vector<SuiteEpisode> Suite::episodes() const {
  const std::size_t n = episode_count();
  if (n > kMaxSuiteEpisodes)
    throw std::invalid_argument("Suite '" + name + "' has " + std::to_string(n) + " episodes, more than the limit " +
                                std::to_string(kMaxSuiteEpisodes));
  std::vector<SuiteEpisode> out;
  out.reserve(n);
  for (std::size_t si = 0; si < scene_sets.size(); ++si) {
    const SuiteSceneSet& s = scene_sets[si];
    for (std::uint64_t k = 0; k < s.seeds; ++k) {
      const std::uint64_t scene_seed = s.first_seed + k;
      for (std::uint64_t e = 0; e < s.episodes_per_scene; ++e) {
        const std::uint64_t eseed = episode_seed(si, scene_seed, e);
        for (std::size_t vi = 0; vi < variants.size(); ++vi) {
          SuiteEpisode ep;
          ep.key = episode_key(s.name, scene_seed, e, variants[vi].name);
          ep.variant_index = vi;
          ep.scene_set_index = si;
          ep.scene_seed = scene_seed;
          ep.episode = e;
          ep.episode_seed = eseed;
          out.push_back(std::move(ep));
        }
      }
    }
  }
  return out;
}

EpisodeConfig Suite::config_for(std::size_t variant_index, std::size_t scene_set_index) const {
  return variant_at(*this, variant_index).apply(set_at(*this, scene_set_index).base);
}

ForestSpec Suite::spec_for(std::size_t scene_set_index) const { return set_at(*this, scene_set_index).spec; }

Forest Suite::scene(std::size_t scene_set_index, std::uint64_t scene_seed) const {
  const SuiteSceneSet& s = set_at(*this, scene_set_index);
  if (!s.mesh) return generate_forest(s.spec, scene_seed);
  if (scene_seed < s.first_seed || scene_seed - s.first_seed >= s.seeds)
    throw std::out_of_range("Suite '" + name + "': scene set '" + s.name + "' has no scene seed " +
                            std::to_string(scene_seed));
  return load_mesh_scene(*s.mesh, static_cast<std::size_t>(scene_seed - s.first_seed));
}

EpisodeIdentity Suite::identity(const SuiteEpisode& e) const {
  EpisodeIdentity id;
  id.suite = name;
  id.variant = variant_at(*this, e.variant_index).name;
  id.scene_set = set_at(*this, e.scene_set_index).name;
  id.scene_seed = e.scene_seed;
  id.episode = e.episode;
  id.episode_seed = e.episode_seed;
  return id;
}

void Suite::validate(const StrategyRegistry& registry) const {
  const std::string where = "suite '" + name + "'";
  if (!is_valid_suite_name(name)) throw std::invalid_argument("suite name '" + name + "' is invalid");
  if (scene_sets.empty()) throw std::invalid_argument(where + ": no scene sets");
  if (variants.empty()) throw std::invalid_argument(where + ": no variants");
  std::set<std::string> names;
  for (const SuiteSceneSet& s : scene_sets) {
    const std::string ctx = where + ", scene set '" + s.name + "'";
    if (!is_valid_suite_name(s.name)) throw std::invalid_argument(ctx + ": invalid name");
    if (!names.insert(s.name).second) throw std::invalid_argument(ctx + ": duplicate name");
    with_context(ctx, [&] {
      check::at_least("SuiteSceneSet.seeds", s.seeds, 1);
      check::at_least("SuiteSceneSet.episodes_per_scene", s.episodes_per_scene, 1);
      check::require(s.first_seed <= std::numeric_limits<std::uint64_t>::max() - (s.seeds - 1),
                     "SuiteSceneSet.first_seed", "must keep first_seed + seeds - 1 within 64 bits", s.first_seed);
    });
    with_context(ctx, [&] { s.spec.validate(); });
    if (s.mesh) with_context(ctx, [&] { s.mesh->validate(); });
    with_context(ctx + " (base configuration)", [&] { s.base.validate(); });
  }
  names.clear();
  for (const VariantSpec& v : variants) {
    const std::string ctx = where + ", variant '" + v.name + "'";
    if (!is_valid_suite_name(v.name)) throw std::invalid_argument(ctx + ": invalid name");
    if (!names.insert(v.name).second) throw std::invalid_argument(ctx + ": duplicate name");
    with_context(ctx, [&] { v.validate(registry); });
    for (std::size_t si = 0; si < scene_sets.size(); ++si)
      with_context(ctx + " on scene set '" + scene_sets[si].name + "'", [&] { v.apply(scene_sets[si].base).validate(); });
  }
  if (episode_count() > kMaxSuiteEpisodes)
    throw std::invalid_argument(where + ": " + std::to_string(episode_count()) + " episodes, more than the limit " +
                                std::to_string(kMaxSuiteEpisodes));
}

nlohmann::json Suite::to_json() const {
  nlohmann::json sets = nlohmann::json::array();
  for (const SuiteSceneSet& s : scene_sets) {
    const nlohmann::json config = rappids::to_json(s.base);
    sets.push_back({{"name", s.name},
                    {"family", s.family},
                    {"first_seed", s.first_seed},
                    {"seeds", s.seeds},
                    {"episodes_per_scene", s.episodes_per_scene},
                    {"spec", forest_spec_to_json(s.spec)},
                    {"base_config", config}});
    if (s.mesh) {
      nlohmann::json mesh = mesh_scene_spec_to_json(*s.mesh);
      mesh["path"] = s.mesh_path_as_written.empty() ? s.mesh->path : s.mesh_path_as_written;
      sets.back()["mesh"] = mesh;
    }
    if (!s.seed_name.empty()) sets.back()["seed_name"] = s.seed_name;  // sweep grid points only
  }
  nlohmann::json vars = nlohmann::json::array();
  for (const VariantSpec& v : variants) vars.push_back(rappids::to_json(v));
  return {{"suite", name},
          {"description", description},
          {"source", source},
          {"seed", seed},
          {"episode_seed_rule", "derive_seed({suite seed, fnv1a64(scene set name), scene seed, episode})"},
          {"episode_order", "scene set, scene seed, episode, variant"},
          {"episode_count", episode_count()},
          {"scene_sets", sets},
          {"variants", vars}};
}

}  // namespace rappids
