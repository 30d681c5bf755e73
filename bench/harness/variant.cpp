#include "bench/harness/variant.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "scenes/check.hpp"

namespace rappids {
namespace {

/// One of the paper's changes: how to switch it on and off.
struct Change {
  const char* name;
  std::function<void(VariantSpec&)> to_paper;    // the paper's choice
  std::function<void(VariantSpec&)> to_rappids;  // the original's choice
};

const std::vector<Change>& changes() {
  static const std::vector<Change> kChanges = {
      {"fov-margin", [](VariantSpec& v) { v.sampler = "fov-margin"; }, [](VariantSpec& v) { v.sampler = "full-fov"; }},
      {"goal-progress", [](VariantSpec& v) { v.utility = "goal-progress"; },
       [](VariantSpec& v) { v.utility = "exploration"; }},
      {"thrust-command", [](VariantSpec& v) { v.acceleration = AccelerationSource::kThrustCommand; },
       [](VariantSpec& v) { v.acceleration = AccelerationSource::kImu; }},
      {"goal-yaw", [](VariantSpec& v) { v.yaw = YawMode::kGoal; }, [](VariantSpec& v) { v.yaw = YawMode::kFixed; }},
      {"velocity-check", [](VariantSpec& v) { v.velocity_check = true; },
       [](VariantSpec& v) { v.velocity_check = false; }},
      {"thrust-adaptation", [](VariantSpec& v) { v.adaptation = ThrustAdaptationMode::kKvKm; },
       [](VariantSpec& v) { v.adaptation = ThrustAdaptationMode::kOff; }},
  };
  return kChanges;
}

}  // namespace

void VariantSpec::validate(const StrategyRegistry& registry) const {
  check::non_empty("VariantSpec.name", name);
  auto where = [&](const std::string& field) { return "variant '" + name + "': " + field; };
  try {
    registry.make_sampler(sampler, sampler_params);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where("sampler: ") + e.what());
  }
  try {
    registry.make_utility(utility, utility_params);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where("utility: ") + e.what());
  }
  try {
    check::positive("VariantSpec.v_max_mps", v_max_mps);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where("") + e.what());
  }
}

EpisodeConfig VariantSpec::apply(EpisodeConfig base) const {
  base.planner.sampler = sampler;
  base.planner.sampler_params = sampler_params;
  base.planner.utility = utility;
  base.planner.utility_params = utility_params;
  base.planner.velocity_limit.enabled = velocity_check;
  base.planner.velocity_limit.v_max = v_max_mps;
  base.vehicle.acceleration_source = acceleration;
  base.vehicle.adaptation.mode = adaptation;
  base.yaw.mode = yaw;
  return base;
}

VariantSpec paper_variant() { return VariantSpec{}; }

VariantSpec rappids_variant() {
  VariantSpec v;
  v.name = "rappids";
  for (const Change& c : changes()) c.to_rappids(v);
  return v;
}

std::vector<VariantSpec> predefined_variants() {
  std::vector<VariantSpec> out{rappids_variant(), paper_variant()};
  for (const Change& c : changes()) {
    VariantSpec v = rappids_variant();
    c.to_paper(v);
    v.name = std::string("rappids+") + c.name;
    out.push_back(v);
  }
  for (const Change& c : changes()) {
    VariantSpec v = paper_variant();
    c.to_rappids(v);
    v.name = std::string("paper-") + c.name;
    out.push_back(v);
  }
  return out;
}

VariantSpec predefined_variant(const std::string& name) {
  std::string names;
  for (const VariantSpec& v : predefined_variants()) {
    if (v.name == name) return v;
    names += (names.empty() ? "" : ", ") + v.name;
  }
  throw std::invalid_argument("unknown variant '" + name + "'; predefined variants: " + names);
}

}  // namespace rappids
