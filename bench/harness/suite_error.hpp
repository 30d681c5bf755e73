#pragma once
// The error of a bad suite file: it names the file, the place in it (line
// and column, 1-based, when known), the key path (e.g. scene_sets[1].density)
// and the offending value as written, e.g.
//   suites/my.yaml:12:14: scene_sets[1].density = -0.5: must be finite and >= 0
// Without a key path (a malformed document): "<file>:<line>:<col>: <problem>: <value>".
#include <stdexcept>
#include <string>

namespace rappids {

class SuiteError : public std::invalid_argument {
 public:
  /// `line`/`column` 1-based, 0 when unknown; `key_path` empty for the whole
  /// document; `value` the offending value as written (may be empty).
  SuiteError(std::string file, int line, int column, std::string key_path, std::string value, std::string problem)
      : std::invalid_argument(format(file, line, column, key_path, value, problem)),
        file_(std::move(file)),
        line_(line),
        column_(column),
        key_path_(std::move(key_path)),
        value_(std::move(value)),
        problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& value() const { return value_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string format(const std::string& file, int line, int column, const std::string& key_path,
                            const std::string& value, const std::string& problem) {
    // Built with append (GCC 12 warns falsely on some `literal + string` chains).
    std::string s = file;
    if (line > 0) {
      s.append(":").append(std::to_string(line));
      if (column > 0) s.append(":").append(std::to_string(column));
    }
    s.append(": ");
    if (key_path.empty()) {
      s.append(problem);
      if (!value.empty()) s.append(": ").append(value);
      return s;
    }
    s.append(key_path);
    if (!value.empty()) s.append(" = ").append(value);
    return s.append(": ").append(problem);
  }

  std::string file_;
  int line_ = 0;
  int column_ = 0;
  std::string key_path_;
  std::string value_;
  std::string problem_;
};

}  // namespace rappids
