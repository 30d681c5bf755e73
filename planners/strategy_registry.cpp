#include "planners/strategy_registry.hpp"

#include <stdexcept>

#include "planners/depth_room_sampler.hpp"
#include "planners/sampler.hpp"
#include "planners/utility.hpp"

namespace rappids {

double ParamReader::get(const std::string& key, double fallback) {
  known_.insert(key);
  const auto it = params_.values().find(key);
  return it == params_.values().end() ? fallback : it->second;
}

void ParamReader::finish() const {
  for (const auto& [key, value] : params_.values()) {
    if (known_.count(key)) continue;
    std::string known;
    for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument("strategy '" + strategy_ + "': unknown parameter '" + key + "' (known: " +
                                (known.empty() ? std::string("none") : known) + ")");
  }
}

namespace {
template <class Map>
std::string list_names(const Map& m) {
  std::string s;
  for (const auto& [name, f] : m) s += (s.empty() ? "" : ", ") + name;
  return s;
}
}  // namespace

void StrategyRegistry::register_sampler(const std::string& name, SamplerFactory factory) {
  if (name.empty() || !factory) throw std::invalid_argument("register_sampler: empty name or factory");
  if (!samplers_.emplace(name, std::move(factory)).second)
    throw std::invalid_argument("register_sampler: '" + name + "' is already registered");
}

void StrategyRegistry::register_utility(const std::string& name, UtilityFactory factory) {
  if (name.empty() || !factory) throw std::invalid_argument("register_utility: empty name or factory");
  if (!utilities_.emplace(name, std::move(factory)).second)
    throw std::invalid_argument("register_utility: '" + name + "' is already registered");
}

std::unique_ptr<Sampler> StrategyRegistry::make_sampler(const std::string& name,
                                                        const StrategyParams& params) const {
  const auto it = samplers_.find(name);
  if (it == samplers_.end())
    throw std::invalid_argument("unknown sampler '" + name + "' (known: " + list_names(samplers_) + ")");
  return it->second(params);
}

std::unique_ptr<Utility> StrategyRegistry::make_utility(const std::string& name,
                                                        const StrategyParams& params) const {
  const auto it = utilities_.find(name);
  if (it == utilities_.end())
    throw std::invalid_argument("unknown utility '" + name + "' (known: " + list_names(utilities_) + ")");
  return it->second(params);
}

StrategyRegistry::Names StrategyRegistry::names() const {
  Names n;
  for (const auto& [name, f] : samplers_) n.samplers.push_back(name);
  for (const auto& [name, f] : utilities_) n.utilities.push_back(name);
  return n;
}

StrategyRegistry make_builtin_strategy_registry() {
  StrategyRegistry r;
  r.register_sampler("full-fov", make_full_fov_sampler);
  r.register_sampler("fov-margin", make_fov_margin_sampler);
  r.register_sampler("depth-room", make_depth_room_sampler);
  r.register_utility("exploration", make_exploration_utility);
  r.register_utility("goal-progress", make_goal_progress_utility);
  return r;
}

}  // namespace rappids
