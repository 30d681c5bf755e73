#pragma once
// Internal formatting helpers shared by the metrics writers (not a public
// interface; included only by metrics/*.cpp).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace rappids::format_detail {

/// JSON value of a double: NaN -> null, +-inf -> "inf"/"-inf", else the number.
inline nlohmann::json json_number(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

/// Shortest round-trip text of a double; NaN -> "", +-inf -> "inf"/"-inf".
inline std::string shortest(double x) {
  if (std::isnan(x)) return {};
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// printf-style fixed / general formatting for tables ("n/a" for NaN); a
/// negative zero result ("-0.00") loses its sign.
inline std::string printf_number(const char* fmt, int digits, double x) {
  if (std::isnan(x)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, digits, x);
  std::string s(buf);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}
inline std::string fixed(double x, int digits) { return printf_number("%.*f", digits, x); }
inline std::string general(double x, int digits) { return printf_number("%.*g", digits, x); }

/// The provenance as indented JSON text. Every "--" (which can only occur
/// inside JSON strings) is written as "-\u002d", an equivalent JSON escape,
/// so that the text can sit inside an HTML comment.
inline std::string provenance_text(const nlohmann::json& provenance) {
  std::string s = provenance.dump(2);
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    out.push_back(s[i]);
    if (s[i] == '-' && i + 1 < s.size() && s[i + 1] == '-') {
      out += "\\u002d";
      ++i;
    }
  }
  return out;
}

/// Each line of `text` prefixed with `prefix`, newline-terminated.
inline std::string prefix_lines(const std::string& text, const std::string& prefix) {
  std::string out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::size_t stop = end == std::string::npos ? text.size() : end;
    out += prefix;
    out.append(text, start, stop - start);
    out.push_back('\n');
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace rappids::format_detail
