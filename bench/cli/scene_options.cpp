#include "bench/cli/scene_options.hpp"

#include <stdexcept>
#include <utility>

#include "bench/cli/commands.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec_json.hpp"
#include "scenes/mesh_scene.hpp"

namespace rappids::cli {

namespace {

constexpr double kBushDensityWhenOn = 0.05;  // [1/m^2]

/// Accepts decimal integers in [0, 2^64 - 1] (CLI11 would wrap "-1").
CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
          return "'" + s + "' is not a non-negative integer";
        const std::string max = "18446744073709551615";  // 2^64 - 1
        const std::string digits = s.substr(std::min(s.find_first_not_of('0'), s.size()));
        if (digits.size() > max.size() || (digits.size() == max.size() && digits > max))
          return "'" + s + "' exceeds 2^64 - 1";
        return "";
      },
      "UINT", "non_negative_integer");
}

}  // namespace

CLI::Validator seed_validator() { return non_negative_integer(); }

ForestSpec SceneSelection::spec() const {
  ForestSpec spec = ForestSpec::preset(family);
  if (density) spec.density = *density;
  if (rough_ground) spec.rough_ground = true;
  if (bushes && spec.bush_density == 0.0) spec.bush_density = kBushDensityWhenOn;
  spec.validate();
  return spec;
}

SelectedScene SceneSelection::resolve() const {
  SelectedScene out;
  if (suite.empty()) {
    if (!set.empty()) throw std::invalid_argument("--set names a scene set of a suite: give --suite FILE too");
    const ForestSpec s = spec();
    out.name = family;
    out.seed = seed;
    out.scene = EpisodeScene{family, seed, s, std::nullopt};
    out.forest = generate_forest(s, seed);
    return out;
  }
  for (const CLI::Option* o : forest_options)
    if (o && o->count() > 0)
      throw std::invalid_argument(o->get_name() + " describes a forest of the options; it cannot be combined with "
                                  "--suite (the suite's scene set gives the scene)");
  Suite loaded = load_suite(suite);
  std::string names;
  for (const SuiteSceneSet& ss : loaded.scene_sets) names += (names.empty() ? "" : ", ") + ss.name;
  std::size_t index = loaded.scene_sets.size();
  if (set.empty()) {
    if (loaded.scene_sets.size() != 1)
      throw std::invalid_argument("suite '" + loaded.name + "' has " + std::to_string(loaded.scene_sets.size()) +
                                  " scene sets: choose one with --set (" + names + ")");
    index = 0;
  } else {
    for (std::size_t i = 0; i < loaded.scene_sets.size(); ++i)
      if (loaded.scene_sets[i].name == set) index = i;
    if (index == loaded.scene_sets.size())
      throw std::invalid_argument("suite '" + loaded.name + "' has no scene set '" + set + "' (it has " + names + ")");
  }
  const SuiteSceneSet& ss = loaded.scene_sets[index];
  out.seed = (seed_option && seed_option->count() > 0) ? seed : ss.first_seed;
  out.name = ss.name;
  out.scene = episode_scene_of(ss, out.seed);
  out.forest = loaded.scene(index, out.seed);
  out.set_index = index;
  out.suite = std::move(loaded);
  return out;
}

nlohmann::json SelectedScene::to_json() const {
  nlohmann::json j;
  j["family"] = scene.family;
  j["seed"] = seed;
  if (scene.mesh) j["mesh"] = mesh_scene_spec_to_json(*scene.mesh);
  else j["spec"] = forest_spec_to_json(scene.spec);
  if (suite) {
    j["suite"] = {{"name", suite->name}, {"source", suite->source}};
    j["scene_set"] = name;
  }
  return j;
}

void add_scene_selection(CLI::App* sub, SceneSelection& s) {
  std::string families;
  for (const auto& n : ForestSpec::preset_names()) families += (families.empty() ? "" : "|") + n;
  s.forest_options = {
      sub->add_option("--family", s.family, "Forest family (" + families + ")")->capture_default_str(),
      sub->add_option("--density", s.density, "Tree density rho [trees/m^2], overrides the family's"),
      sub->add_flag("--rough-ground", s.rough_ground, "Rough (height-field) ground instead of a flat one"),
      sub->add_flag("--bushes", s.bushes, "Add bushes (0.05 per m^2 unless the family has some)")};
  s.seed_option = sub->add_option("--seed", s.seed, "Scene seed (0 to 2^64-1; with --suite default the set's first)")
                      ->check(seed_validator())
                      ->capture_default_str();
  sub->add_option("--suite", s.suite,
                  "A suite file: the scene is scene --seed of its scene set --set (a forest or a mesh set), "
                  "instead of the forest options")
      ->check(kNotEmpty);
  sub->add_option("--set", s.set, "The suite's scene set (default: its only one)")->check(kNotEmpty);
}

}  // namespace rappids::cli
