#pragma once
// The one reader of JSON-lines record files: a run's episodes.jsonl (read
// back for reports, resume, merge, replay and the gallery) and the committed
// episodes.jsonl.gz. One JSON object per '\n'-terminated line, compact, with
// sorted keys (as JsonlAppender and write_jsonl_atomic write them).
//
// - Plain or gzip, told by content (the gzip magic bytes, whatever the
//   name); streamed in chunks, so a file larger than memory can be read as
//   long as the records wanted fit.
// - Lines are numbered from 1; blank lines (spaces, tabs, '\r' only) are
//   skipped but counted. Every error is a std::runtime_error naming the file
//   ("<path>: ..." or "<path>:<line>: ...").
// - A last line without its newline is a torn write (the writer died inside
//   write(2)): it is dropped, and with `repair` a plain file is truncated to
//   its last complete line (a gzip file is only ever read).
// - With `keys`, only the records of those keys are parsed: the key of a
//   line is found by text (`"key":"<key>"`, which a compact record holds
//   once, at its top level: keys hold no '"' or '\\' and inside strings every
//   '"' is escaped), so a gigabyte of unwanted frames costs a scan for '\n'
//   and for the key, not a parse.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace rappids {

/// What reading a file that does not exist gives.
enum class MissingRecordFile {
  kError,  ///< std::runtime_error "cannot read '<path>': no such file"
  kEmpty,  ///< no records (a run not started yet)
};

struct RecordLinesOptions {
  /// A missing file: an error, or no records.
  MissingRecordFile missing = MissingRecordFile::kError;
  /// Truncate a plain file's torn last line off the file (resume does,
  /// before it appends); false: only skip it.
  bool repair = false;
  /// If set, only the records whose "key" is one of these, each once (the
  /// first record of a key counts; later ones are not parsed). Every
  /// non-blank line must then have a "key" (else the file is not a run's
  /// records: an error naming the line).
  std::optional<std::set<std::string>> keys;
  /// With `keys`: a wanted key without a record is an error naming the file
  /// and the key (false: such keys are simply absent).
  bool require_every_key = false;
};

/// Calls `on_record(record, line)` for every record (a JSON object; `line`
/// its 1-based line number) in file order. Errors: see above; an exception
/// thrown by `on_record` passes through unchanged.
void for_each_record_line(const std::filesystem::path& path, const RecordLinesOptions& options,
                          const std::function<void(nlohmann::json&& record, std::size_t line)>& on_record);

/// The complete, non-blank lines of a file as text, without parsing them:
/// `on_line(text, key, line)` with the line's bytes (no newline), its "key"
/// found by text as above (empty if it has none) and its 1-based number, in
/// file order. Plain or gzip, missing file, torn last line and `repair` as
/// for for_each_record_line; `options.keys` must be unset
/// (std::invalid_argument). What a caller does to copy or sort records
/// without a parse (the canonical order, jsonl_file.hpp).
void for_each_record_text(const std::filesystem::path& path, const RecordLinesOptions& options,
                          const std::function<void(std::string_view text, std::string_view key, std::size_t line)>&
                              on_line);

/// The records of a file in file order (see for_each_record_line).
std::vector<nlohmann::json> read_record_lines(const std::filesystem::path& path,
                                              const RecordLinesOptions& options = {});

}  // namespace rappids
