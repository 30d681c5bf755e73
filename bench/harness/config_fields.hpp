#pragma once
// The harness's side of the field tables (scenes/fields.hpp): reading a
// struct's fields from a suite file's section, and writing them into
// run.json's resolved configuration (config_json.cpp).
#include <climits>
#include <initializer_list>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/harness/yaml_reader.hpp"
#include "scenes/fields.hpp"

namespace rappids {

/// The parts joined: the keys of a section holding several structs' fields
/// and other keys, e.g. joined_keys({fields::suite_keys<A>(), {"camera"}}).
inline std::vector<std::string> joined_keys(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> keys;
  for (const std::vector<std::string>& p : parts) keys.insert(keys.end(), p.begin(), p.end());
  return keys;
}

/// Reads one field's value `v` into `out`; a value that does not meet the
/// requirement is a SuiteError at v: "<requirement> [<unit>]".
template <class T>
void read_field(const YamlValue& v, const fields::Field<T>& f, T& out) {
  switch (f.type) {
    case fields::Type::kNumber: {
      const double x = v.as_number();
      if (!f.rule.accepts(x)) v.fail(f.requirement_with_unit());
      out.*f.double_member = x;
      return;
    }
    case fields::Type::kInteger: {
      const std::int64_t x = v.as_integer();
      if (x < INT_MIN || x > INT_MAX || !f.rule.accepts(static_cast<double>(x))) v.fail(f.requirement_with_unit());
      out.*f.int_member = static_cast<int>(x);
      return;
    }
    case fields::Type::kFlag: out.*f.bool_member = v.as_bool(); return;
    case fields::Type::kChoice:
      if (!f.set_choice_by_name(out, v.as_string())) v.fail(f.requirement());
      return;
  }
}

/// Reads those of T's fields that `m` holds (by their suite keys; `m` must
/// know them, see fields::suite_keys) into `out`, in table order. Rules
/// between fields are the caller's (m.get(key) gives the values to blame).
template <class T>
void read_fields(const YamlMap& m, T& out) {
  for (const fields::Field<T>& f : T::field_table()) {
    if (!f.in_suites) continue;
    if (const std::optional<YamlValue> v = m.get(f.suite_name())) read_field(*v, f, out);
  }
}

/// Writes t's fields into the JSON object j, each under `prefix` + its
/// run.json key: numbers as numbers (ints as integers), flags as booleans,
/// choices by name. A field written "unless default" is left out when it
/// equals T{}'s.
template <class T>
void write_fields(nlohmann::json& j, const T& t, const std::string& prefix = "") {
  const T defaults{};
  for (const fields::Field<T>& f : T::field_table()) {
    if (f.written == fields::Written::kUnlessDefault && f.same(t, defaults)) continue;
    nlohmann::json& out = j[prefix + f.json_name()];
    switch (f.type) {
      case fields::Type::kNumber: out = t.*f.double_member; break;
      case fields::Type::kInteger: out = t.*f.int_member; break;
      case fields::Type::kFlag: out = t.*f.bool_member; break;
      case fields::Type::kChoice: {
        const char* name = f.choice_name(t);
        out = name ? name : "unknown";
        break;
      }
    }
  }
}

}  // namespace rappids
