#include "bench/harness/jsonl_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rappids {
namespace {

std::runtime_error io_error(const std::string& what, const std::filesystem::path& path) {
  return std::runtime_error(what + " '" + path.string() + "': " + std::strerror(errno));
}

void write_all(int fd, const std::string& data, const std::filesystem::path& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw io_error("cannot write", path);
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

JsonlAppender::JsonlAppender(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw io_error("cannot open for appending", path);
}

JsonlAppender::~JsonlAppender() {
  if (fd_ >= 0) ::close(fd_);
}

JsonlAppender::JsonlAppender(JsonlAppender&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

JsonlAppender& JsonlAppender::operator=(JsonlAppender&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

void JsonlAppender::append(const nlohmann::json& record) {
  std::string line = record.dump();
  line.push_back('\n');
  write_all(fd_, line, path_);
  if (::fdatasync(fd_) != 0) throw io_error("cannot sync", path_);
}

std::vector<nlohmann::json> read_jsonl(const std::filesystem::path& path, bool repair) {
  std::vector<nlohmann::json> records;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!std::filesystem::exists(path)) return records;
    throw io_error("cannot read", path);
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t begin = 0, line_no = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {  // torn last line
      if (repair) std::filesystem::resize_file(path, begin);
      break;
    }
    ++line_no;
    if (end > begin) {
      try {
        records.push_back(nlohmann::json::parse(text.begin() + static_cast<std::ptrdiff_t>(begin),
                                                text.begin() + static_cast<std::ptrdiff_t>(end)));
      } catch (const nlohmann::json::parse_error& e) {
        throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": malformed record: " + e.what());
      }
    }
    begin = end + 1;
  }
  return records;
}

void write_jsonl_atomic(const std::filesystem::path& path, const std::vector<nlohmann::json>& records) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw io_error("cannot write", tmp);
    for (const auto& r : records) out << r.dump() << '\n';
    out.flush();
    if (!out) throw io_error("cannot write", tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace rappids
