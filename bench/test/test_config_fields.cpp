// The config structs whose fields are listed once (scenes/fields.hpp, issue
// 17), each through the code that uses its table: its own validate() rejects
// a bad value of every field, naming the field and the value; the suite
// parser reads every key into its field, rejects a bad value at its file,
// line and key with the table's requirement and unit, and allows exactly
// the table's keys in the struct's section; and what run.json gets
// (write_fields) reads back (read_fields) to the same struct.
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/harness/config_fields.hpp"
#include "bench/harness/episode_config.hpp"
#include "bench/harness/suite.hpp"
#include "bench/harness/yaml_reader.hpp"

namespace rappids {
namespace {

// --- where each struct lives --------------------------------------------------

/// Per struct: its name in messages, the key path of its suite section, the
/// other keys that section allows, and the struct in a resolved config.
template <class T>
struct Where;

template <>
struct Where<EpisodeSettings> {
  static constexpr const char* kName = "EpisodeSettings";
  static constexpr const char* kSection = "episode";
  static std::vector<std::string> section_keys() {
    return joined_keys({fields::suite_keys<EpisodeSettings>(), {"goal_distance", "camera", "battery"}});
  }
  static const EpisodeSettings& in(const EpisodeConfig& c) { return c.settings; }
};

template <>
struct Where<BatteryParams> {
  static constexpr const char* kName = "BatteryParams";
  static constexpr const char* kSection = "episode.battery";
  static std::vector<std::string> section_keys() { return fields::suite_keys<BatteryParams>(); }
  static const BatteryParams& in(const EpisodeConfig& c) { return c.vehicle.battery; }
};

/// The planner section holds the fields of PlannerBudget, CollisionCheckerConfig and InputLimits.
std::vector<std::string> planner_section_keys() {
  return joined_keys({{"platform"}, fields::suite_keys<PlannerBudget>(), fields::suite_keys<CollisionCheckerConfig>(),
                      fields::suite_keys<InputLimits>()});
}

template <>
struct Where<InputLimits> {
  static constexpr const char* kName = "InputLimits";
  static constexpr const char* kSection = "planner";
  static std::vector<std::string> section_keys() { return planner_section_keys(); }
  static const InputLimits& in(const EpisodeConfig& c) { return c.planner.input_limits; }
};

template <>
struct Where<CollisionCheckerConfig> {
  static constexpr const char* kName = "CollisionCheckerConfig";
  static constexpr const char* kSection = "planner";
  static std::vector<std::string> section_keys() { return planner_section_keys(); }
  static const CollisionCheckerConfig& in(const EpisodeConfig& c) { return c.planner.collision; }
};

template <>
struct Where<PlannerBudget> {
  static constexpr const char* kName = "PlannerBudget";
  static constexpr const char* kSection = "planner";
  static std::vector<std::string> section_keys() { return planner_section_keys(); }
  static const PlannerBudget& in(const EpisodeConfig& c) { return c.planner.budget; }
};

template <>
struct Where<PinholeIntrinsics> {
  static constexpr const char* kName = "PinholeIntrinsics";
  static constexpr const char* kSection = "episode.camera";
  static std::vector<std::string> section_keys() {
    return joined_keys({fields::suite_keys<PinholeIntrinsics>(), fields::suite_keys<DepthNoise>()});
  }
  static const PinholeIntrinsics& in(const EpisodeConfig& c) { return c.camera.intrinsics; }
};

template <>
struct Where<DepthNoise> {
  static constexpr const char* kName = "DepthNoise";
  static constexpr const char* kSection = "episode.camera";
  static std::vector<std::string> section_keys() { return Where<PinholeIntrinsics>::section_keys(); }
  static const DepthNoise& in(const EpisodeConfig& c) { return c.camera.noise; }
};

// --- values from the rules ----------------------------------------------------

/// A value the rule rejects: past an end, or a sign it forbids, or NaN.
double bad_value(const fields::Rule& r) {
  std::vector<double> tries;
  switch (r.kind) {
    case fields::Rule::Kind::kFinite: tries = {INFINITY}; break;
    case fields::Rule::Kind::kPositive: tries = {0.0}; break;
    case fields::Rule::Kind::kNonNegative: tries = {-0.5}; break;
    case fields::Rule::Kind::kInterval: tries = {r.lo_open ? r.lo : r.lo - 1, r.hi_open ? r.hi : r.hi + 1}; break;
  }
  tries.push_back(-2.0);
  tries.push_back(NAN);
  for (const double x : tries)
    if (!r.accepts(x)) return x;
  ADD_FAILURE() << "no bad value for " << r.text(false);
  return NAN;
}

/// A value the rule accepts other than `current` (an integer for integer fields).
double other_good_value(const fields::Rule& r, double current, bool integer) {
  const double mid = r.kind == fields::Rule::Kind::kInterval ? 0.5 * (r.lo + r.hi) : 1.0;
  for (double x : {current * 1.5, current * 0.5, current + 1, current - 1, mid, 1.0, 0.5, 2.0}) {
    if (integer) x = std::round(x);
    if (x != current && r.accepts(x)) return x;
  }
  ADD_FAILURE() << "no other good value than " << current << " for " << r.text(integer);
  return current;
}

/// The struct with this field set to another valid value than it holds.
template <class T>
T with_other_value(T t, const fields::Field<T>& f) {
  switch (f.type) {
    case fields::Type::kNumber: t.*f.double_member = other_good_value(f.rule, t.*f.double_member, false); break;
    case fields::Type::kInteger:
      t.*f.int_member = static_cast<int>(other_good_value(f.rule, t.*f.int_member, true));
      break;
    case fields::Type::kFlag: t.*f.bool_member = !(t.*f.bool_member); break;
    case fields::Type::kChoice: {
      const int now = f.get_choice(t);
      for (std::size_t i = 0; i < f.choices; ++i)
        if (f.choice_values[i] != now) {
          f.set_choice(t, f.choice_values[i]);
          break;
        }
      break;
    }
  }
  return t;
}

/// A number as a YAML scalar (".nan", ".inf", "-.inf", "0.25").
std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return check::number(x);
}

/// The field's value in t as a YAML scalar.
template <class T>
std::string yaml_value(const T& t, const fields::Field<T>& f) {
  switch (f.type) {
    case fields::Type::kNumber: return yaml_number(t.*f.double_member);
    case fields::Type::kInteger: return std::to_string(t.*f.int_member);
    case fields::Type::kFlag: return t.*f.bool_member ? "true" : "false";
    case fields::Type::kChoice: return f.choice_name(t);
  }
  return "";
}

/// A suite with `entry` ("key: value") in the section at key path `section`
/// (a planner section also names a platform, which some budgets need).
std::string suite_with(const std::string& section, const std::string& entry) {
  std::string body = entry;
  if (section == "planner") body = entry.empty() ? "platform: xavier" : "platform: xavier, " + entry;
  std::string path = section, nested = "{" + body + "}";
  for (std::size_t dot; (dot = path.rfind('.')) != std::string::npos; path.resize(dot))
    nested = "{" + path.substr(dot + 1) + ": " + nested + "}";
  return "suite: t\nscene_sets: [{name: a, seeds: 1}]\nvariants: [paper]\n" + path + ": " + nested + "\n";
}

template <class T>
std::string error_of(const T& t) {
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// --- the tests ------------------------------------------------------------------

template <class T>
class ConfigFields : public ::testing::Test {};
using Structs = ::testing::Types<EpisodeSettings, BatteryParams, InputLimits, CollisionCheckerConfig, PlannerBudget,
                                 PinholeIntrinsics, DepthNoise>;
TYPED_TEST_SUITE(ConfigFields, Structs);

TYPED_TEST(ConfigFields, TheDefaultsAreValid) { EXPECT_EQ(error_of(TypeParam{}), ""); }

TYPED_TEST(ConfigFields, ValidateRejectsABadValueOfEveryFieldNamingIt) {
  using T = TypeParam;
  int checked = 0;
  for (const fields::Field<T>& f : T::field_table()) {
    T t;
    switch (f.type) {
      case fields::Type::kNumber: t.*f.double_member = bad_value(f.rule); break;
      case fields::Type::kInteger: t.*f.int_member = static_cast<int>(bad_value(f.rule)); break;
      case fields::Type::kFlag: continue;  // any bool is fine
      case fields::Type::kChoice: f.set_choice(t, 99); break;
    }
    const std::string expected =
        std::string(Where<T>::kName) + "." + f.name + " " + f.requirement() + ", got " + check::number(f.value(t));
    EXPECT_EQ(error_of(t), expected);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TYPED_TEST(ConfigFields, TheSuiteParserReadsEveryKeyIntoItsField) {
  using T = TypeParam;
  const T base = Where<T>::in(parse_suite(suite_with(Where<T>::kSection, ""), "t.yaml").scene_sets[0].base);
  for (const fields::Field<T>& f : T::field_table()) {
    if (!f.in_suites) continue;
    const T want = with_other_value(base, f);
    ASSERT_FALSE(f.same(want, base)) << f.name;
    const std::string text = suite_with(Where<T>::kSection, f.suite_name() + ": " + yaml_value(want, f));
    const Suite s = parse_suite(text, "t.yaml");
    EXPECT_TRUE(f.same(Where<T>::in(s.scene_sets[0].base), want)) << text;
  }
}

TYPED_TEST(ConfigFields, TheSuiteParserLocatesABadValueWithTheRequirementAndUnit) {
  using T = TypeParam;
  for (const fields::Field<T>& f : T::field_table()) {
    if (!f.in_suites || f.type == fields::Type::kFlag) continue;
    const std::string bad = f.type == fields::Type::kChoice ? "bogus" : yaml_number(bad_value(f.rule));
    const std::string text = suite_with(Where<T>::kSection, f.suite_name() + ": " + bad);
    try {
      parse_suite(text, "t.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const SuiteError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.key_path(), std::string(Where<T>::kSection) + "." + f.suite_name()) << what;
      EXPECT_NE(what.find(f.type == fields::Type::kChoice ? f.requirement() : f.requirement_with_unit()),
                std::string::npos)
          << what;
      EXPECT_GT(e.line(), 0) << what;
      EXPECT_GT(e.column(), 0) << what;
    }
  }
}

/// The keys the suite parser lists as known in a section, from the error for an unknown key.
std::vector<std::string> known_keys_of(const std::string& section) {
  try {
    parse_suite(suite_with(section, "no_such_key: 1"), "t.yaml");
  } catch (const SuiteError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.key_path(), section + ".no_such_key") << what;
    EXPECT_GT(e.line(), 0) << what;
    const std::string head = "known keys here: ";
    const std::size_t from = what.find(head), to = what.find(')', from);
    EXPECT_NE(from, std::string::npos) << what;
    std::vector<std::string> keys;
    std::stringstream list(what.substr(from + head.size(), to - from - head.size()));
    for (std::string k; std::getline(list, k, ',');) keys.push_back(k.substr(k.find_first_not_of(' ')));
    return keys;
  }
  ADD_FAILURE() << "an unknown key was accepted in " << section;
  return {};
}

TYPED_TEST(ConfigFields, TheSectionAllowsExactlyTheTablesKeys) {
  using T = TypeParam;
  const std::vector<std::string> known = known_keys_of(Where<T>::kSection);
  const std::vector<std::string> want = Where<T>::section_keys();
  EXPECT_EQ(std::set<std::string>(known.begin(), known.end()), std::set<std::string>(want.begin(), want.end()));
  EXPECT_EQ(known.size(), want.size());
  for (const std::string& k : fields::suite_keys<T>())
    EXPECT_NE(std::find(known.begin(), known.end(), k), known.end()) << k;
}

TYPED_TEST(ConfigFields, WhatRunJsonGetsReadsBackToTheSameStruct) {
  using T = TypeParam;
  T sample;
  for (const fields::Field<T>& f : T::field_table()) sample = with_other_value(sample, f);
  nlohmann::json written = nlohmann::json::object();
  write_fields(written, sample);
  // Every field is written (none is at its default here), under its run.json key.
  EXPECT_EQ(written.size(), T::field_table().size()) << written.dump();
  nlohmann::json as_suite = nlohmann::json::object();
  for (const fields::Field<T>& f : T::field_table()) {
    ASSERT_TRUE(written.contains(f.json_name())) << f.name;
    if (f.in_suites) as_suite[f.suite_name()] = written[f.json_name()];
  }
  // JSON is YAML: the suite reader reads it as a section.
  const YamlValue section = parse_yaml_document(as_suite.dump(), "written.json");
  const YamlMap m(section, fields::suite_keys<T>());
  T back;
  read_fields(m, back);
  for (const fields::Field<T>& f : T::field_table()) {
    if (!f.in_suites) continue;
    EXPECT_TRUE(f.same(back, sample)) << f.name << " in " << as_suite.dump();
  }
  EXPECT_EQ(error_of(back), "");
  // A field written only when it differs from the default is left out at the default.
  nlohmann::json defaults = nlohmann::json::object();
  write_fields(defaults, T{});
  for (const fields::Field<T>& f : T::field_table())
    EXPECT_EQ(defaults.contains(f.json_name()), f.written == fields::Written::kAlways) << f.name;
}

}  // namespace
}  // namespace rappids
