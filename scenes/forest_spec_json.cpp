#include "scenes/forest_spec_json.hpp"

#include <stdexcept>
#include <string>

namespace rappids {
namespace {

// Calls f(name, member) for every field of a ForestSpec (const or not), so
// that writing and reading share one list of names.
template <class Spec, class F>
void for_each_field(Spec& s, F&& f) {
  f("length", s.length);
  f("width", s.width);
  f("density", s.density);
  f("trunk_radius", s.trunk_radius);
  f("trunk_height", s.trunk_height);
  f("taper", s.taper);
  f("max_lean", s.max_lean);
  f("trunk_sink", s.trunk_sink);
  f("branch_count", s.branch_count);
  f("branch_length", s.branch_length);
  f("branch_radius", s.branch_radius);
  f("branch_taper", s.branch_taper);
  f("branch_height", s.branch_height);
  f("branch_elevation", s.branch_elevation);
  f("bush_density", s.bush_density);
  f("bush_radius", s.bush_radius);
  f("bush_lift", s.bush_lift);
  f("rough_ground", s.rough_ground);
  f("ground_roughness", s.ground_roughness);
  f("ground_wavelength", s.ground_wavelength);
  f("ground_cell", s.ground_cell);
  f("ground_margin", s.ground_margin);
  f("clearing_radius", s.clearing_radius);
  f("flight_height", s.flight_height);
  f("goal_distance", s.goal_distance);
}

nlohmann::json to_value(double v) { return v; }
nlohmann::json to_value(bool v) { return v; }
nlohmann::json to_value(const Interval& r) { return nlohmann::json::array({r.min, r.max}); }
nlohmann::json to_value(const IntInterval& r) { return nlohmann::json::array({r.min, r.max}); }

[[noreturn]] void type_error(const std::string& name, const char* what) {
  throw std::invalid_argument("ForestSpec." + name + " must be " + what);
}

void from_value(const std::string& name, const nlohmann::json& j, double& v) {
  if (!j.is_number()) type_error(name, "a number");
  v = j.get<double>();
}
void from_value(const std::string& name, const nlohmann::json& j, bool& v) {
  if (!j.is_boolean()) type_error(name, "true or false");
  v = j.get<bool>();
}
void from_value(const std::string& name, const nlohmann::json& j, Interval& r) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    type_error(name, "an array [min, max] of numbers");
  r.min = j[0].get<double>();
  r.max = j[1].get<double>();
}
void from_value(const std::string& name, const nlohmann::json& j, IntInterval& r) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer())
    type_error(name, "an array [min, max] of integers");
  const auto lo = j[0].get<long long>(), hi = j[1].get<long long>();
  if (lo < -1000000 || lo > 1000000 || hi < -1000000 || hi > 1000000)
    type_error(name, "an array [min, max] of integers within +-1e6");
  r.min = static_cast<int>(lo);
  r.max = static_cast<int>(hi);
}

}  // namespace

nlohmann::json forest_spec_to_json(const ForestSpec& spec) {
  nlohmann::json j = nlohmann::json::object();
  for_each_field(spec, [&](const char* name, const auto& member) { j[name] = to_value(member); });
  return j;
}

ForestSpec forest_spec_from_json(const nlohmann::json& j, ForestSpec base) {
  if (!j.is_object()) throw std::invalid_argument("ForestSpec must be a JSON object");
  std::size_t used = 0;
  for_each_field(base, [&](const char* name, auto& member) {
    const auto it = j.find(name);
    if (it == j.end()) return;
    from_value(name, *it, member);
    ++used;
  });
  if (used != j.size()) {
    for (const auto& [key, value] : j.items()) {
      bool known = false;
      for_each_field(base, [&](const char* name, const auto&) { known = known || key == name; });
      if (!known) throw std::invalid_argument("ForestSpec: unknown field '" + key + "'");
    }
  }
  base.validate();
  return base;
}

}  // namespace rappids
