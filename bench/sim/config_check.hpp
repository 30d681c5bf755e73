#pragma once
// Small helpers for the validate() methods of the bench/sim config structs:
// each throws std::invalid_argument naming the field and the bad value.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rappids::sim_check {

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

inline void finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail(field, "must be finite", v);
}
inline void positive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0.0)) fail(field, "must be finite and > 0", v);
}
inline void non_negative(const std::string& field, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) fail(field, "must be finite and >= 0", v);
}
/// lo <= v <= hi (both inclusive).
inline void in_range(const std::string& field, double v, double lo, double hi) {
  if (!(std::isfinite(v) && v >= lo && v <= hi)) {
    fail(field, "must be in [" + number(lo) + ", " + number(hi) + "]", v);
  }
}

}  // namespace rappids::sim_check
