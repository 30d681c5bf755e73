#pragma once
// The one way a validate() method reports a bad value: std::invalid_argument
// with "<Struct>.<field> <requirement>, got <value>", the value written as
// the shortest text that reads back to the same double ("0.6", "nan",
// "-inf", never "0.000000"). Header-only, no dependencies (target
// rappids_check), used by every library's config structs.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rappids::check {

/// The shortest text that reads back as v ("2.4", "nan", "-inf").
inline std::string number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// Throws std::invalid_argument("<field> <requirement>, got <value>").
[[noreturn]] inline void fail(const std::string& field, const std::string& requirement, double value) {
  throw std::invalid_argument(field + " " + requirement + ", got " + number(value));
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

}  // namespace rappids::check
