#include "bench/harness/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <stdexcept>

namespace rappids {
namespace {

constexpr const char* kStrTag = "tag:yaml.org,2002:str";

bool is_plain(const YAML::Node& n) { return n.Tag() == "?" || n.Tag().empty(); }

bool is_bool_text(const std::string& s) {
  return s == "true" || s == "True" || s == "TRUE" || s == "false" || s == "False" || s == "FALSE";
}
// Hand-written matchers (std::regex recurses per character and overflows
// the stack on a scalar of some ten thousand digits).
bool all_of(std::string_view s, bool (*digit)(char)) {
  return !s.empty() && std::all_of(s.begin(), s.end(), digit);
}
bool is_dec(char c) { return c >= '0' && c <= '9'; }
bool is_hex(char c) { return is_dec(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
bool is_oct(char c) { return c >= '0' && c <= '7'; }
std::string_view without_sign(std::string_view s) {
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.remove_prefix(1);
  return s;
}

/// [-+]?[0-9]+ | 0x[0-9a-fA-F]+ | 0o[0-7]+
bool is_integer_text(std::string_view s) {
  if (s.substr(0, 2) == "0x") return all_of(s.substr(2), is_hex);
  if (s.substr(0, 2) == "0o") return all_of(s.substr(2), is_oct);
  return all_of(without_sign(s), is_dec);
}

/// [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)? | [-+]?\.(inf|Inf|INF) | \.(nan|NaN|NAN)
bool is_float_text(std::string_view s) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return true;
  s = without_sign(s);
  if (s == ".inf" || s == ".Inf" || s == ".INF") return true;
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < s.size() && is_dec(s[i])) ++i;
    return i - from;
  };
  const std::size_t whole = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    if (digits() == 0 && whole == 0) return false;  // "." alone
  } else if (whole == 0) {
    return false;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  constexpr std::size_t kMax = 80;
  if (s.size() > kMax) s = s.substr(0, kMax - 3) + "...";
  return s;
}

/// Counts the values a document holds once its aliases are expanded, from
/// the parser's events (so before anything is expanded), and stops the
/// parse (a SuiteError) as soon as the count exceeds kMaxYamlValues or an
/// alias refers to a value that contains it.
class ExpansionGuard : public YAML::EventHandler {
 public:
  explicit ExpansionGuard(std::string file) : file_(std::move(file)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = size_of_.find(anchor);
    if (it == size_of_.end())
      fail(mark, "an alias refers to a value that contains it (a recursive alias cannot be expanded)");
    add(mark, it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open_.push_back({mark, anchor, 1});
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open_.push_back({mark, anchor, 1});
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    YAML::Mark mark;
    YAML::anchor_t anchor;
    std::uint64_t size;  // this collection and everything in it, expanded
  };

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) size_of_[anchor] = 1;
    add(mark, 1);
  }
  void close() {
    const Open done = open_.back();
    open_.pop_back();
    if (done.anchor != YAML::NullAnchor) size_of_[done.anchor] = done.size;
    if (!open_.empty()) {
      add(done.mark, done.size);
    } else {
      total_ = done.size;  // the root
    }
  }
  void add(const YAML::Mark& mark, std::uint64_t size) {
    if (open_.empty()) return;
    std::uint64_t& into = open_.back().size;
    // The sum of the open collections' sizes bounds the expanded document.
    into = size > kMaxYamlValues ? kMaxYamlValues + 1 : into + size;
    std::uint64_t sum = 0;
    for (const Open& o : open_) sum += o.size;
    if (into > kMaxYamlValues || sum > kMaxYamlValues)
      fail(mark, "the document expands to more than " + std::to_string(kMaxYamlValues) +
                     " values through its aliases (*name); a suite needs far fewer");
  }
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& problem) const {
    throw SuiteError(file_, mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1, "", "", problem);
  }

  std::string file_;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, std::uint64_t> size_of_;
  std::uint64_t total_ = 0;
};

}  // namespace

const char* yaml_kind_name(YamlKind kind) {
  switch (kind) {
    case YamlKind::kNull: return "null";
    case YamlKind::kBool: return "a boolean";
    case YamlKind::kInteger: return "an integer";
    case YamlKind::kFloat: return "a number";
    case YamlKind::kString: return "a string";
    case YamlKind::kMap: return "a mapping";
    case YamlKind::kSequence: return "a list";
  }
  return "?";
}

YamlValue::YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

int YamlValue::line() const {
  const YAML::Mark m = node_.Mark();
  return m.is_null() ? 0 : m.line + 1;
}

int YamlValue::column() const {
  const YAML::Mark m = node_.Mark();
  return m.is_null() ? 0 : m.column + 1;
}

YamlKind YamlValue::kind() const {
  if (!node_.IsDefined() || node_.IsNull()) return YamlKind::kNull;
  if (node_.IsMap()) return YamlKind::kMap;
  if (node_.IsSequence()) return YamlKind::kSequence;
  if (node_.Tag() == kStrTag || node_.Tag() == "!") return YamlKind::kString;
  if (!is_plain(node_)) fail("unsupported YAML tag '" + node_.Tag() + "' (only !!str is allowed)");
  const std::string& s = node_.Scalar();
  if (is_bool_text(s)) return YamlKind::kBool;
  if (is_integer_text(s)) return YamlKind::kInteger;
  if (is_float_text(s)) return YamlKind::kFloat;
  return YamlKind::kString;
}

void YamlValue::fail(const std::string& problem) const {
  throw SuiteError(*file_, line(), column(), path_, text(), problem);
}

void YamlValue::wrong_kind(const char* expected) const {
  fail(std::string("must be ") + expected + ", not " + yaml_kind_name(kind()));
}

std::string YamlValue::as_string() const {
  const YamlKind k = kind();
  if (k == YamlKind::kString) return node_.Scalar();
  if (k == YamlKind::kInteger || k == YamlKind::kFloat || k == YamlKind::kBool)
    fail(std::string("must be a string, not ") + yaml_kind_name(k) + " (quote it to use it as text)");
  wrong_kind("a string");
}

bool YamlValue::as_bool() const {
  if (kind() != YamlKind::kBool) wrong_kind("true or false");
  const char c = node_.Scalar()[0];
  return c == 't' || c == 'T';
}

std::int64_t YamlValue::as_integer() const {
  if (kind() != YamlKind::kInteger) wrong_kind("an integer");
  std::string s = node_.Scalar();
  int base = 10;
  if (s.rfind("0x", 0) == 0) {
    base = 16;
    s = s.substr(2);
  } else if (s.rfind("0o", 0) == 0) {
    base = 8;
    s = s.substr(2);
  } else if (!s.empty() && s[0] == '+') {
    s = s.substr(1);
  }
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
  if (ec != std::errc() || ptr != s.data() + s.size()) fail("integer out of range (64-bit signed)");
  return v;
}

double YamlValue::as_number() const {
  const YamlKind k = kind();
  if (k == YamlKind::kInteger) return static_cast<double>(as_integer());
  if (k != YamlKind::kFloat) wrong_kind("a number");
  std::string s = node_.Scalar();
  const bool negative = !s.empty() && s[0] == '-';
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s = s.substr(1);
  if (s == ".inf" || s == ".Inf" || s == ".INF")
    return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();
  if (s[0] == '.') s = "0" + s;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) fail("number out of range");
  return negative ? -v : v;
}

std::vector<YamlValue> YamlValue::elements() const {
  if (kind() != YamlKind::kSequence) wrong_kind("a list");
  std::vector<YamlValue> out;
  std::size_t i = 0;
  for (const YAML::Node& n : node_) out.push_back(child(n, path_ + "[" + std::to_string(i++) + "]"));
  return out;
}

nlohmann::json YamlValue::to_json() const {
  switch (kind()) {
    case YamlKind::kNull: return nullptr;
    case YamlKind::kBool: return as_bool();
    case YamlKind::kInteger: return as_integer();
    case YamlKind::kFloat: return as_number();
    case YamlKind::kString: return node_.Scalar();
    case YamlKind::kSequence: {
      nlohmann::json a = nlohmann::json::array();
      for (const YamlValue& e : elements()) a.push_back(e.to_json());
      return a;
    }
    case YamlKind::kMap: {
      YamlMap m(*this);  // checks keys
      nlohmann::json o = nlohmann::json::object();
      for (auto it = node_.begin(); it != node_.end(); ++it) {
        const std::string key = it->first.Scalar();
        o[key] = child(it->second, m.child_path(key)).to_json();
      }
      return o;
    }
  }
  return nullptr;
}

std::string YamlValue::text() const {
  if (!node_.IsDefined() || node_.IsNull()) return "null";
  if (node_.IsScalar()) {
    const std::string& s = node_.Scalar();
    return one_line(is_plain(node_) && !s.empty() ? s : "'" + s + "'");
  }
  YAML::Emitter e;
  e << YAML::Flow << node_;
  return one_line(e.c_str());
}

YamlMap::YamlMap(const YamlValue& value) : YamlMap(value, {}) {}

YamlMap::YamlMap(const YamlValue& value, std::vector<std::string> known_keys)
    : self_(value), known_(std::move(known_keys)) {
  if (value.kind() != YamlKind::kMap) value.fail(std::string("must be a mapping, not ") + yaml_kind_name(value.kind()));
  std::set<std::string> seen;
  const YAML::Node& n = value.node();
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar()) {
      const YamlValue key = value.child(it->first, value.path());
      key.fail("mapping keys must be plain names, not " + std::string(yaml_kind_name(key.kind())));
    }
    const std::string k = it->first.Scalar();
    const YamlValue key_at = value.child(it->first, child_path(k));
    const YamlValue val = value.child(it->second, child_path(k));
    if (!seen.insert(k).second)
      throw SuiteError(key_at.file(), key_at.line(), key_at.column(), key_at.path(), val.text(),
                       "duplicate key '" + k + "'");
    if (!known_.empty() && std::find(known_.begin(), known_.end(), k) == known_.end()) {
      std::string names;
      for (const std::string& kk : known_) names += (names.empty() ? "" : ", ") + kk;
      throw SuiteError(key_at.file(), key_at.line(), key_at.column(), key_at.path(), val.text(),
                       "unknown key '" + k + "' (known keys here: " + names + ")");
    }
    entries_.push_back({k, val});
  }
}

std::string YamlMap::child_path(const std::string& key) const {
  return self_.path().empty() ? key : self_.path() + "." + key;
}

std::optional<YamlValue> YamlMap::get(const std::string& key) const {
  if (!known_.empty() && std::find(known_.begin(), known_.end(), key) == known_.end())
    throw std::logic_error("YamlMap::get: '" + key + "' is not a known key of " + self_.path());
  for (const Entry& e : entries_)
    if (e.key == key) return e.value;
  return std::nullopt;
}

YamlValue YamlMap::require(const std::string& key) const {
  if (std::optional<YamlValue> v = get(key)) return *v;
  throw SuiteError(self_.file(), self_.line(), self_.column(), child_path(key), "",
                   "missing (a required key)");
}

bool YamlMap::contains(const std::string& key) const {
  for (const Entry& e : entries_)
    if (e.key == key) return true;
  return false;
}

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_) out.push_back(e.key);
  return out;
}

YamlValue parse_yaml_document(const std::string& text, const std::string& file) {
  std::vector<YAML::Node> docs;
  try {
    {  // refuse alias bombs before anything is expanded
      std::istringstream in(text);
      YAML::Parser parser(in);
      ExpansionGuard guard(file);
      while (parser.HandleNextDocument(guard)) {
      }
    }
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    std::string quoted;
    if (line > 0) {
      std::istringstream in(text);
      std::string l;
      for (int i = 0; i < line && std::getline(in, l); ++i) {
      }
      quoted = "line " + std::to_string(line) + " reads '" + one_line(l) + "'";
    }
    throw SuiteError(file, line, column, "", quoted, "malformed YAML: " + e.msg);
  }
  if (docs.empty() || (docs.size() == 1 && docs[0].IsNull()))
    throw SuiteError(file, 0, 0, "", "", "the file holds no YAML document (it is empty)");
  if (docs.size() > 1)
    throw SuiteError(file, 0, 0, "", "",
                     "the file holds " + std::to_string(docs.size()) + " YAML documents; a suite is exactly one");
  return YamlValue(docs[0], std::make_shared<const std::string>(file), "");
}

}  // namespace rappids
