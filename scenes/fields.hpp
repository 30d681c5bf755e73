#pragma once
// Config structs that describe their fields once (issue 17). A struct lists
// its fields in one table beside it,
//
//   static constexpr auto field_table() {
//     return std::array{
//         fields::number("min_tail_time_s", &EpisodeSettings::min_tail_time_s, fields::non_negative(), "s"),
//         fields::flag("record_frames", &EpisodeSettings::record_frames), ...};
//   }
//
// (name, member, requirement, unit), and everything else comes from that
// list: its validate() (fields::validate below: "<Struct>.<field>
// <requirement>, got <value>" through check.hpp), the suite parser's reading
// of its section and the keys that section allows, each bad value a located
// error "<requirement> [<unit>]" (bench/harness/config_fields.hpp), and its
// part of run.json's resolved configuration (the same header). Rules
// between fields (camera_rate_hz <= control_rate_hz, max_range > min_range)
// stay code after the table's part.
//
// Kinds of field: number (double), integer (int), flag (bool) and choice
// (an enum, with the names suite files and run.json use). Requirements:
// finite, positive, non_negative, the four intervals [lo, hi], (lo, hi],
// [lo, hi), (lo, hi), each optionally ".or_off()" (-1 accepted too: no
// limit). A field may have another key in suite files or run.json than its
// name, may be left out of suite files, and may be written to run.json only
// when it differs from the default (so that existing run files keep their
// bytes). Header-only, no dependencies but check.hpp (target rappids_check);
// no YAML or JSON here.
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "scenes/check.hpp"

namespace rappids::fields {

// --- requirements -----------------------------------------------------------

/// What a number must be; made by the functions below.
struct Rule {
  enum class Kind { kFinite, kPositive, kNonNegative, kInterval };
  Kind kind = Kind::kFinite;
  double lo = 0.0, hi = 0.0;              ///< kInterval's ends ...
  bool lo_open = false, hi_open = false;  ///< ... and whether each is left out
  bool off = false;                       ///< -1 is accepted too ("no limit")

  /// The same rule, also accepting -1 (a limit switched off).
  constexpr Rule or_off() const {
    Rule r = *this;
    r.off = true;
    return r;
  }

  /// Whether v meets the rule (never NaN or an infinity, except -1 with off).
  bool accepts(double v) const {
    if (off && v == -1.0) return true;
    if (!std::isfinite(v)) return false;
    switch (kind) {
      case Kind::kFinite: return true;
      case Kind::kPositive: return v > 0.0;
      case Kind::kNonNegative: return v >= 0.0;
      case Kind::kInterval: return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    }
    return false;
  }

  /// The requirement as messages say it: "must be finite and > 0", "must be
  /// in (0, 3600]", "must be in [1, 1000000], or -1 (off)". For integer
  /// fields without "finite", the ends written as integers.
  std::string text(bool integer) const {
    const auto end = [integer](double x) { return integer ? std::to_string(static_cast<long long>(x)) : check::number(x); };
    std::string s;
    switch (kind) {
      case Kind::kFinite: s = "must be finite"; break;
      case Kind::kPositive: s = integer ? "must be > 0" : "must be finite and > 0"; break;
      case Kind::kNonNegative: s = integer ? "must be >= 0" : "must be finite and >= 0"; break;
      case Kind::kInterval:
        s = std::string("must be in ") + (lo_open ? "(" : "[") + end(lo) + ", " + end(hi) + (hi_open ? ")" : "]");
        break;
    }
    return off ? s + ", or -1 (off)" : s;
  }
};

/// An interval, each end in or out.
constexpr Rule interval(double lo, bool lo_open, double hi, bool hi_open) {
  Rule r;
  r.kind = Rule::Kind::kInterval;
  r.lo = lo;
  r.hi = hi;
  r.lo_open = lo_open;
  r.hi_open = hi_open;
  return r;
}
constexpr Rule of_kind(Rule::Kind kind) {
  Rule r;
  r.kind = kind;
  return r;
}

/// Any finite number.
constexpr Rule finite() { return of_kind(Rule::Kind::kFinite); }
/// Finite and > 0.
constexpr Rule positive() { return of_kind(Rule::Kind::kPositive); }
/// Finite and >= 0.
constexpr Rule non_negative() { return of_kind(Rule::Kind::kNonNegative); }
/// [lo, hi]
constexpr Rule closed(double lo, double hi) { return interval(lo, false, hi, false); }
/// (lo, hi]
constexpr Rule open_closed(double lo, double hi) { return interval(lo, true, hi, false); }
/// [lo, hi)
constexpr Rule closed_open(double lo, double hi) { return interval(lo, false, hi, true); }
/// (lo, hi)
constexpr Rule open(double lo, double hi) { return interval(lo, true, hi, true); }

// --- enum names -------------------------------------------------------------

/// One value of an enum and its name in suite files and run.json.
template <class E>
struct Named {
  E value;
  const char* name;
};

/// The name of `v` (nullptr if it has none).
template <class E, std::size_t N>
const char* name_of(const Named<E> (&names)[N], E v) {
  for (const Named<E>& n : names)
    if (n.value == v) return n.name;
  return nullptr;
}

/// The value named `name`; false if none is.
template <class E, std::size_t N>
bool value_of(const Named<E> (&names)[N], std::string_view name, E& out) {
  for (const Named<E>& n : names)
    if (name == n.name) {
      out = n.value;
      return true;
    }
  return false;
}

/// "none | model | measured".
template <class E, std::size_t N>
std::string names_text(const Named<E> (&names)[N]) {
  std::string s;
  for (const Named<E>& n : names) s += (s.empty() ? "" : " | ") + std::string(n.name);
  return s;
}

// --- fields -----------------------------------------------------------------

enum class Type { kNumber, kInteger, kFlag, kChoice };
/// When run.json holds a field: always, or only when it differs from the
/// struct's default (fields added after run files were written).
enum class Written { kAlways, kUnlessDefault };
/// The most names a choice may have.
inline constexpr std::size_t kMaxChoices = 8;

/// One field of the config struct T. Made by number(), integer(), flag(),
/// choice() below; the modifiers (suite_key(), ...) return a changed copy.
template <class T>
struct Field {
  const char* name = "";        ///< the member's name, in messages "<Struct>.<name>"
  Type type = Type::kNumber;
  double T::*double_member = nullptr;  ///< kNumber's member
  int T::*int_member = nullptr;        ///< kInteger's member
  bool T::*bool_member = nullptr;      ///< kFlag's member
  int (*get_choice)(const T&) = nullptr;  ///< kChoice: the enum member as int ...
  void (*set_choice)(T&, int) = nullptr;  ///< ... and back
  std::array<int, kMaxChoices> choice_values{};
  std::array<const char*, kMaxChoices> choice_names{};
  std::size_t choices = 0;
  Rule rule;                         ///< kNumber, kInteger
  const char* unit = "";             ///< "s", "m/s^2", ... ("": none)
  const char* suite_key_ = nullptr;  ///< the key in suite files, if not `name`
  const char* json_key_ = nullptr;   ///< the key in run.json, if not `name`
  bool in_suites = true;             ///< suite files may set it
  Written written = Written::kAlways;

  /// Suite files call it `key`.
  constexpr Field suite_key(const char* key) const {
    Field f = *this;
    f.suite_key_ = key;
    return f;
  }
  /// run.json calls it `key`.
  constexpr Field json_key(const char* key) const {
    Field f = *this;
    f.json_key_ = key;
    return f;
  }
  /// Suite files may not set it.
  constexpr Field not_in_suites() const {
    Field f = *this;
    f.in_suites = false;
    return f;
  }
  /// run.json holds it only when it differs from T{}'s.
  constexpr Field written_unless_default() const {
    Field f = *this;
    f.written = Written::kUnlessDefault;
    return f;
  }

  std::string suite_name() const { return suite_key_ ? suite_key_ : name; }
  std::string json_name() const { return json_key_ ? json_key_ : name; }

  /// The value as a number (a choice's enum value; a flag 0 or 1), for messages.
  double value(const T& t) const {
    switch (type) {
      case Type::kNumber: return t.*double_member;
      case Type::kInteger: return t.*int_member;
      case Type::kFlag: return t.*bool_member ? 1.0 : 0.0;
      case Type::kChoice: return get_choice(t);
    }
    return 0.0;
  }
  /// Whether t's value meets the requirement (a choice: has a name).
  bool accepts(const T& t) const {
    switch (type) {
      case Type::kNumber:
      case Type::kInteger: return rule.accepts(value(t));
      case Type::kFlag: return true;
      case Type::kChoice: return choice_name(t) != nullptr;
    }
    return false;
  }
  /// "must be finite and >= 0", "must be one of off | stereo" ("" for a flag).
  std::string requirement() const {
    switch (type) {
      case Type::kNumber: return rule.text(false);
      case Type::kInteger: return rule.text(true);
      case Type::kFlag: return "";
      case Type::kChoice: {
        std::string s;
        for (std::size_t i = 0; i < choices; ++i) s += (i ? " | " : "") + std::string(choice_names[i]);
        return "must be one of " + s;
      }
    }
    return "";
  }
  /// requirement() and the unit: "must be finite and >= 0 [s]".
  std::string requirement_with_unit() const {
    return *unit ? requirement() + " [" + unit + "]" : requirement();
  }

  /// kChoice: the name of t's value (nullptr if it has none) ...
  const char* choice_name(const T& t) const {
    const int v = get_choice(t);
    for (std::size_t i = 0; i < choices; ++i)
      if (choice_values[i] == v) return choice_names[i];
    return nullptr;
  }
  /// ... and setting it by name (false: no such name).
  bool set_choice_by_name(T& t, std::string_view s) const {
    for (std::size_t i = 0; i < choices; ++i)
      if (s == choice_names[i]) {
        set_choice(t, choice_values[i]);
        return true;
      }
    return false;
  }

  /// Whether a and b hold the same value of this field.
  bool same(const T& a, const T& b) const {
    switch (type) {
      case Type::kNumber: return a.*double_member == b.*double_member;
      case Type::kInteger: return a.*int_member == b.*int_member;
      case Type::kFlag: return a.*bool_member == b.*bool_member;
      case Type::kChoice: return get_choice(a) == get_choice(b);
    }
    return false;
  }
};

/// A double member.
template <class T>
constexpr Field<T> number(const char* name, double T::*member, Rule rule, const char* unit = "") {
  Field<T> f;
  f.name = name;
  f.type = Type::kNumber;
  f.double_member = member;
  f.rule = rule;
  f.unit = unit;
  return f;
}

/// An int member (its rule's ends are integers).
template <class T>
constexpr Field<T> integer(const char* name, int T::*member, Rule rule, const char* unit = "") {
  Field<T> f;
  f.name = name;
  f.type = Type::kInteger;
  f.int_member = member;
  f.rule = rule;
  f.unit = unit;
  return f;
}

/// A bool member.
template <class T>
constexpr Field<T> flag(const char* name, bool T::*member) {
  Field<T> f;
  f.name = name;
  f.type = Type::kFlag;
  f.bool_member = member;
  return f;
}

template <class M>
struct MemberOf;
template <class C, class V>
struct MemberOf<V C::*> {
  using Class = C;
  using Value = V;
};

/// An enum member M with its names: choice<&S::mode>("mode", kModeNames).
template <auto M, class E, std::size_t N>
constexpr Field<typename MemberOf<decltype(M)>::Class> choice(const char* name, const Named<E> (&names)[N]) {
  using C = typename MemberOf<decltype(M)>::Class;
  static_assert(std::is_same_v<typename MemberOf<decltype(M)>::Value, E>, "the names are of another enum");
  static_assert(N <= kMaxChoices, "more names than kMaxChoices");
  Field<C> f;
  f.name = name;
  f.type = Type::kChoice;
  f.get_choice = [](const C& c) { return static_cast<int>(c.*M); };
  f.set_choice = [](C& c, int v) { c.*M = static_cast<E>(v); };
  for (std::size_t i = 0; i < N; ++i) {
    f.choice_values[i] = static_cast<int>(names[i].value);
    f.choice_names[i] = names[i].name;
  }
  f.choices = N;
  return f;
}

// --- what a table gives -----------------------------------------------------

/// Checks every field of t against its requirement, in table order: the
/// first bad one throws std::invalid_argument("<struct_name>.<name>
/// <requirement>, got <value>") (check::fail).
template <class T>
void validate(const T& t, const char* struct_name) {
  for (const Field<T>& f : T::field_table())
    if (!f.accepts(t)) check::fail(std::string(struct_name) + "." + f.name, f.requirement(), f.value(t));
}

/// The keys suite files may use for T's fields, in table order.
template <class T>
std::vector<std::string> suite_keys() {
  std::vector<std::string> keys;
  for (const Field<T>& f : T::field_table())
    if (f.in_suites) keys.push_back(f.suite_name());
  return keys;
}

}  // namespace rappids::fields
