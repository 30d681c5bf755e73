#include "bench/cli/scene_options.hpp"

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

void add_scene_selection(CLI::App* sub, SceneSelection& s) {
  std::string families;
  for (const auto& n : ForestSpec::preset_names()) families += (families.empty() ? "" : "|") + n;
  sub->add_option("--family", s.family, "Forest family (" + families + ")")->capture_default_str();
  sub->add_option("--density", s.density, "Tree density rho [trees/m^2], overrides the family's");
  sub->add_option("--seed", s.seed, "Scene seed (0 to 2^64-1)")->check(seed_validator())->capture_default_str();
  sub->add_flag("--rough-ground", s.rough_ground, "Rough (height-field) ground instead of a flat one");
  sub->add_flag("--bushes", s.bushes, "Add bushes (0.05 per m^2 unless the family has some)");
}

}  // namespace rappids::cli
