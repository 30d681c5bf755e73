#pragma once
// One episode of a suite, exactly as `rappids-bench run` flies it: the one
// code path shared by the suite runner (suite_run.cpp) and `replay`, so that
// a replayed episode cannot drift from the recorded one.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/episode.hpp"
#include "bench/harness/suite.hpp"
#include "planners/strategy_registry.hpp"

namespace rappids {

/// Flies episode `e` of `suite`: its scene set's forest for its scene seed
/// (on an Embree device of its own, so calls may run on parallel threads),
/// suite.config_for(variant, scene set), suite.identity(e). With
/// `force_frames` the per-frame records are kept even if the suite's
/// record_frames is false (nothing else changes: the record's totals are
/// the same either way). `observers` watch the flight (EpisodeOptions;
/// they cannot change it: `gallery` attaches one). Throws what run_episode
/// throws.
EpisodeOutput run_suite_episode(const Suite& suite, const SuiteEpisode& e, const StrategyRegistry& registry,
                                bool force_frames = false, const std::vector<EpisodeObserver*>& observers = {});

/// The record (JSON, without "key") of episode `e` whose run threw `message`:
/// its identity, end "error" and the message.
nlohmann::json suite_episode_error_record(const Suite& suite, const SuiteEpisode& e, const std::string& message);

}  // namespace rappids
