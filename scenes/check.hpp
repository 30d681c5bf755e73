#pragma once
// The one way a validate() method reports a bad value: std::invalid_argument
// with "<Struct>.<field> <requirement>, got <value>", the value written as
// the shortest text that reads back to the same double ("0.6", "nan",
// "-inf", never "0.000000"), an integer as it is ("100000", not "1e+05"), a
// string quoted ("\"avx3\""). Header-only, no dependencies (target
// rappids_check), used by every library's config structs.
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace rappids::check {

/// The shortest text that reads back as v ("2.4", "nan", "-inf").
inline std::string number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
/// An integer in full ("100000", "-1"; bool is no integer here).
template <std::integral T>
  requires(!std::same_as<T, bool>)
std::string number(T v) {
  return std::to_string(v);
}

/// A string value as a message shows it: in double quotes ("\"avx3\"").
inline std::string quoted(std::string_view s) {
  std::string out;  // appended (GCC 12's -Wrestrict misreads "\"" + std::string(s))
  out.reserve(s.size() + 2);
  out.push_back('"');
  out.append(s);
  out.push_back('"');
  return out;
}

/// Throws std::invalid_argument("<field> <requirement>, got <value_text>"),
/// `value_text` already written (number(), quoted(), "absent", ...).
[[noreturn]] inline void fail_text(const std::string& field, const std::string& requirement,
                                   const std::string& value_text) {
  throw std::invalid_argument(field + " " + requirement + ", got " + value_text);
}

/// Throws std::invalid_argument("<field> <requirement>, got <value>").
[[noreturn]] inline void fail(const std::string& field, const std::string& requirement, double value) {
  fail_text(field, requirement, number(value));
}
template <std::integral T>
  requires(!std::same_as<T, bool>)
[[noreturn]] void fail(const std::string& field, const std::string& requirement, T value) {
  fail_text(field, requirement, number(value));
}

/// "<name>[<i>]".
inline std::string indexed(const std::string& name, std::size_t i) {
  std::ostringstream os;
  os << name << '[' << i << ']';
  return os.str();
}

/// Throws unless `ok`: for requirements the helpers below do not cover.
inline void require(bool ok, const std::string& field, const std::string& requirement, double value) {
  if (!ok) fail(field, requirement, value);
}
template <std::integral T>
  requires(!std::same_as<T, bool>)
void require(bool ok, const std::string& field, const std::string& requirement, T value) {
  if (!ok) fail(field, requirement, value);
}
inline void finite(const std::string& field, double v) { require(std::isfinite(v), field, "must be finite", v); }
inline void positive(const std::string& field, double v) {
  require(std::isfinite(v) && v > 0.0, field, "must be finite and > 0", v);
}
inline void non_negative(const std::string& field, double v) {
  require(std::isfinite(v) && v >= 0.0, field, "must be finite and >= 0", v);
}
/// lo <= v <= hi (both inclusive).
inline void in_range(const std::string& field, double v, double lo, double hi) {
  require(std::isfinite(v) && v >= lo && v <= hi, field, "must be in [" + number(lo) + ", " + number(hi) + "]", v);
}
/// v > lo, finite.
inline void greater(const std::string& field, double v, double lo, const std::string& lo_name) {
  require(std::isfinite(v) && v > lo, field, "must be finite and > " + lo_name + " (" + number(lo) + ")", v);
}

/// An integer count or index: v >= lo.
template <std::integral T>
  requires(!std::same_as<T, bool>)
void at_least(const std::string& field, T v, std::type_identity_t<T> lo) {
  require(v >= lo, field, "must be >= " + number(lo), v);
}
/// An integer in [lo, hi] (both inclusive).
template <std::integral T>
  requires(!std::same_as<T, bool>)
void in_range(const std::string& field, T v, std::type_identity_t<T> lo, std::type_identity_t<T> hi) {
  require(v >= lo && v <= hi, field, "must be in [" + number(lo) + ", " + number(hi) + "]", v);
}

/// A name that must be given: "must not be empty, got \"\"".
inline void non_empty(const std::string& field, const std::string& v) {
  if (v.empty()) fail_text(field, "must not be empty", check::quoted(v));
}
/// A string enum: "must be one of auto, sse2, got \"avx3\"".
inline void one_of(const std::string& field, const std::string& v, std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (const std::string_view a : allowed) {
    if (v == a) return;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  fail_text(field, "must be one of " + list, check::quoted(v));
}

}  // namespace rappids::check
