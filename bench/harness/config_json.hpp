#pragma once
// The resolved configuration of an episode as JSON, for provenance: every
// result file says exactly what ran.
#include <nlohmann/json.hpp>

#include "bench/harness/episode_config.hpp"
#include "bench/harness/variant.hpp"

namespace rappids {

nlohmann::json to_json(const VariantSpec& v);
nlohmann::json to_json(const EpisodeConfig& c);
nlohmann::json to_json(const StrategyParams& p);

}  // namespace rappids
