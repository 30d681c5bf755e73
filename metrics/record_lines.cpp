#include "metrics/record_lines.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace rappids {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::runtime_error line_error(const fs::path& path, std::size_t line, const std::string& what) {
  return std::runtime_error(path.string() + ":" + std::to_string(line) + ": " + what);
}

bool blank(std::string_view line) { return line.find_first_not_of(" \t\r") == std::string_view::npos; }

// The "key" of a compact record line, found by text (see the header);
// empty if the line has none.
std::string_view line_key(std::string_view line) {
  constexpr std::string_view kTag = "\"key\":\"";
  const std::size_t at = line.find(kTag);
  if (at == std::string_view::npos) return {};
  const std::size_t begin = at + kTag.size(), end = line.find('"', begin);
  return end == std::string_view::npos ? std::string_view() : line.substr(begin, end - begin);
}

// A file read in chunks through zlib, which reads a file without the gzip
// magic bytes as it is ("transparent"), so plain and gzip take one path.
class ChunkReader {
 public:
  explicit ChunkReader(const fs::path& path) : path_(path) {
    errno = 0;
    gz_ = gzopen(path.c_str(), "rb");
    if (!gz_) throw std::runtime_error("cannot read '" + path.string() + "': " + std::strerror(errno ? errno : ENOMEM));
    gzbuffer(gz_, 1u << 17);
  }
  ~ChunkReader() {
    if (gz_) gzclose(gz_);
  }
  ChunkReader(const ChunkReader&) = delete;
  ChunkReader& operator=(const ChunkReader&) = delete;

  /// Up to `size` bytes into `data`; 0 at the end of the file.
  std::size_t read(char* data, std::size_t size) {
    const int n = gzread(gz_, data, static_cast<unsigned>(size));
    if (n < 0) {
      const int saved = errno;
      int err = Z_OK;
      const std::string what = gzerror(gz_, &err);
      if (err == Z_ERRNO) throw std::runtime_error("cannot read '" + path_.string() + "': " + std::strerror(saved));
      throw std::runtime_error("cannot decompress '" + path_.string() + "': " + what);
    }
    return static_cast<std::size_t>(n);
  }

  /// Whether the file is gzip (valid once read has been called).
  bool compressed() { return gzdirect(gz_) == 0; }

  /// Closes the file; throws if a gzip stream ended early.
  void close() {
    const int status = gzclose(gz_);
    gz_ = nullptr;
    if (status != Z_OK) throw std::runtime_error("cannot decompress '" + path_.string() + "' (truncated?)");
  }

 private:
  fs::path path_;
  gzFile gz_ = nullptr;
};

json parse_record(std::string_view line, const fs::path& path, std::size_t line_no) {
  json r;
  try {
    r = json::parse(line);
  } catch (const json::parse_error& e) {
    throw line_error(path, line_no, std::string("malformed record: ") + e.what());
  }
  if (!r.is_object()) throw line_error(path, line_no, std::string("not a JSON object, got ") + r.type_name());
  return r;
}

void require_keys(const fs::path& path, const RecordLinesOptions& options, const std::set<std::string>& found) {
  if (!options.keys || !options.require_every_key) return;
  std::string missing;
  std::size_t count = 0;
  for (const std::string& k : *options.keys) {
    if (found.count(k)) continue;
    if (++count <= 5) missing += (count > 1 ? "', '" : "'") + k;
  }
  if (count == 0) return;
  throw std::runtime_error(path.string() + ": no record of " + missing + "'" +
                           (count > 5 ? " (" + std::to_string(count) + " keys in all)" : std::string()));
}

}  // namespace

namespace {

// Every complete line, blank ones included (they count), then the torn-line
// repair; false if the file is missing (and that is allowed).
bool for_each_line(const fs::path& path, const RecordLinesOptions& options,
                   const std::function<void(std::string_view line, std::size_t line_no)>& take) {
  std::error_code ec;
  if (!fs::exists(path, ec) && !ec) {
    if (options.missing == MissingRecordFile::kError)
      throw std::runtime_error("cannot read '" + path.string() + "': no such file");
    return false;
  }
  ChunkReader in(path);
  std::size_t line_no = 0;
  std::vector<char> chunk(1u << 16);
  std::string pending;          // the bytes after the last '\n' so far
  std::uintmax_t complete = 0;  // the bytes of the complete lines so far
  while (const std::size_t got = in.read(chunk.data(), chunk.size())) {
    const std::size_t scanned = pending.size();  // holds no '\n'
    pending.append(chunk.data(), got);
    std::size_t begin = 0;
    for (std::size_t end = scanned; (end = pending.find('\n', end)) != std::string::npos; begin = ++end)
      take(std::string_view(pending).substr(begin, end - begin), ++line_no);
    complete += begin;
    pending.erase(0, begin);
  }
  const bool compressed = in.compressed();
  in.close();
  if (!pending.empty() && options.repair && !compressed) fs::resize_file(path, complete);  // a torn last line
  return true;
}

}  // namespace

void for_each_record_line(const fs::path& path, const RecordLinesOptions& options,
                          const std::function<void(json&& record, std::size_t line)>& on_record) {
  std::set<std::string> found;  // with keys: the keys already given
  const auto take = [&](std::string_view line, std::size_t line_no) {
    if (!options.keys) {
      if (!blank(line)) on_record(parse_record(line, path, line_no), line_no);
      return;
    }
    const std::string key(line_key(line));
    if (key.empty()) {
      if (blank(line)) return;
      throw line_error(path, line_no, "not an episode record (no \"key\"; is this a rappids-bench run directory?)");
    }
    if (!options.keys->count(key) || found.count(key)) return;
    json r = parse_record(line, path, line_no);
    const auto own = r.find("key");
    if (own == r.end() || !own->is_string() || own->get_ref<const std::string&>() != key) return;  // not its own key
    found.insert(key);
    on_record(std::move(r), line_no);
  };
  for_each_line(path, options, take);
  require_keys(path, options, found);
}

void for_each_record_text(const fs::path& path, const RecordLinesOptions& options,
                          const std::function<void(std::string_view text, std::string_view key, std::size_t line)>&
                              on_line) {
  if (options.keys) throw std::invalid_argument("for_each_record_text: RecordLinesOptions.keys must be unset");
  for_each_line(path, options, [&](std::string_view line, std::size_t line_no) {
    if (!blank(line)) on_line(line, line_key(line), line_no);
  });
}

std::vector<json> read_record_lines(const fs::path& path, const RecordLinesOptions& options) {
  std::vector<json> out;
  for_each_record_line(path, options, [&](json&& record, std::size_t) { out.push_back(std::move(record)); });
  return out;
}

}  // namespace rappids
