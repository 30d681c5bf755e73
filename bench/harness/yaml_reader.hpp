#pragma once
// Strict, path-aware reading of one YAML document (yaml-cpp), for suite
// files. Every value knows its file, key path (e.g. scene_sets[1].density)
// and line, so every error (a SuiteError) can name all three and the value.
//
// Scalars are typed by the YAML 1.2 core schema, not by yaml-cpp's lenient
// conversions: plain `true`/`false` (also True, TRUE, ...) are booleans;
// `~`, `null` and an empty value are null; plain decimal, 0x hex and 0o octal
// integers are integers; plain decimal floats (1.5, -2e-3, .5) and .inf,
// -.inf, .nan are floats; everything else, and every quoted scalar, is a
// string. So `off`, `yes` and `no` are strings (YAML 1.1 booleans are not),
// and "1" (quoted) is a string, not a number.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "bench/harness/suite_error.hpp"

namespace rappids {

/// The core-schema type of a YAML value.
enum class YamlKind { kNull, kBool, kInteger, kFloat, kString, kMap, kSequence };
/// "null", "a boolean", "an integer", "a number", "a string", "a mapping", "a list".
const char* yaml_kind_name(YamlKind kind);

class YamlValue {
 public:
  /// `file` names the source in errors; `path` is this value's key path
  /// ("" for the document root).
  YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);

  const std::string& file() const { return *file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  int line() const;    ///< 1-based; 0 if unknown
  int column() const;  ///< 1-based; 0 if unknown

  /// Throws SuiteError for an unsupported explicit tag (only !!str is allowed).
  YamlKind kind() const;
  bool is_null() const { return kind() == YamlKind::kNull; }

  /// Typed reads; a value of another kind is a SuiteError naming the path,
  /// the value and the expected kind.
  std::string as_string() const;    ///< a string scalar (quote names that look like numbers)
  bool as_bool() const;             ///< true | false
  std::int64_t as_integer() const;  ///< an integer (a float such as 2.0 is an error)
  double as_number() const;         ///< an integer or a float (may be inf or nan: check ranges)
  /// The elements of a list, with paths "<path>[i]".
  std::vector<YamlValue> elements() const;

  /// The value as JSON (mapping -> object, list -> array, scalars typed as
  /// above). Duplicate or non-scalar mapping keys are SuiteErrors.
  nlohmann::json to_json() const;

  /// The value as written, on one line, at most ~80 characters ("null" for null).
  std::string text() const;

  /// A value reached from this one (for YamlMap and elements()).
  YamlValue child(YAML::Node node, std::string path) const { return YamlValue(std::move(node), file_, std::move(path)); }

  /// Throws SuiteError(file, line, column, path, text(), problem).
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  [[noreturn]] void wrong_kind(const char* expected) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

/// A YAML mapping with string keys, read by key. Constructed with the list
/// of keys a section knows, it rejects any other key at once (naming it, its
/// position and value, and listing the known keys). Duplicate keys are
/// always rejected.
class YamlMap {
 public:
  /// Any keys allowed. `value` must be a mapping (SuiteError otherwise).
  explicit YamlMap(const YamlValue& value);
  /// Only `known_keys` allowed.
  YamlMap(const YamlValue& value, std::vector<std::string> known_keys);

  /// The value under `key`, if present (std::logic_error if `key` is not a
  /// known key: a bug in the reader, not in the file).
  std::optional<YamlValue> get(const std::string& key) const;
  /// The value under `key`; SuiteError naming "<path>.<key>" if missing.
  YamlValue require(const std::string& key) const;
  bool contains(const std::string& key) const;
  /// The keys present, in file order.
  std::vector<std::string> keys() const;
  const YamlValue& value() const { return self_; }
  /// "<path>.<key>" (or "<key>" at the root).
  std::string child_path(const std::string& key) const;

 private:
  struct Entry {
    std::string key;
    YamlValue value;
  };
  YamlValue self_;
  std::vector<Entry> entries_;
  std::vector<std::string> known_;  // empty: any key
};

/// The most values (scalars, lists, mappings) a document may hold once its
/// aliases are expanded: a guard against alias bombs (a few hundred bytes of
/// nested anchors that expand to billions of values). Shipped suites hold a
/// few hundred.
inline constexpr std::uint64_t kMaxYamlValues = 100'000;

/// Parses exactly one YAML document. Malformed YAML, an empty file, more
/// than one document, a document expanding beyond kMaxYamlValues values or
/// holding a recursive alias are SuiteErrors naming `file` and the line (and
/// quoting the offending line where the YAML is malformed); the expansion is
/// checked on the parser's events, before anything is expanded.
YamlValue parse_yaml_document(const std::string& text, const std::string& file);

}  // namespace rappids
