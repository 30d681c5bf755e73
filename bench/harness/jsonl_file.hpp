#pragma once
// The JSON-lines file a run appends its episode records to. Each record is
// written whole on an O_APPEND descriptor and synced, so a crash or kill
// loses at most the records not yet written; a torn last line (the process
// died inside write) is detected and cut off on resume (the one reader,
// metrics/record_lines.hpp, with `repair`). A failed append
// (disk full, I/O error) cuts the file back to its last whole record before
// it throws, so the file always ends in a whole record or, if even that cut
// fails, in a torn line that resume cuts off.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "metrics/file_write.hpp"

namespace rappids {

/// Append-only writer (move-only; closes on destruction).
class JsonlAppender {
 public:
  /// Every write goes through `write` (::write if empty; tests inject faults).
  explicit JsonlAppender(const std::filesystem::path& path, WriteFunction write = {});
  ~JsonlAppender();
  JsonlAppender(JsonlAppender&& other) noexcept;
  JsonlAppender& operator=(JsonlAppender&& other) noexcept;
  JsonlAppender(const JsonlAppender&) = delete;
  JsonlAppender& operator=(const JsonlAppender&) = delete;

  /// Appends one record as one line and syncs it to disk. Not thread-safe:
  /// callers serialise. On failure the file is cut back to its length before
  /// the call and std::runtime_error names the file and the cause.
  void append(const nlohmann::json& record);

 private:
  int fd_ = -1;
  std::filesystem::path path_;
  WriteFunction write_;
};

/// Writes records to `path` atomically (metrics/file_write.hpp).
void write_jsonl_atomic(const std::filesystem::path& path, const std::vector<nlohmann::json>& records,
                        const WriteFunction& write = {});

/// Rewrites the record file `path` atomically in the canonical order, by
/// key, each line's bytes as they are (no parse and re-dump: the main job's
/// 660 MB of records are copied, not re-encoded). Every line must have a
/// key, and keys must be unique: otherwise std::runtime_error naming the
/// file and line, and the file is left as it was.
void sort_jsonl_by_key(const std::filesystem::path& path, const WriteFunction& write = {});

}  // namespace rappids
