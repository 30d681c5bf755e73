#include "bench/harness/provenance.hpp"

#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "metrics/file_write.hpp"
#include "rappids_build_info.hpp"

namespace rappids {

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

nlohmann::json provenance(const std::string& command) {
  return {{"git_commit", build_info::kGitCommit},
          {"compiler", build_info::kCompiler},
          {"compiler_flags", build_info::kCompilerFlags},
          {"build_type", build_info::kBuildType},
          {"host", host_name()},
          {"cpu", cpu_model()},
          {"hardware_threads", static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN))},
          {"time_utc", utc_now_iso8601()},
          {"command", command}};
}

void write_text_file_atomic(const std::string& path, const std::string& text) { write_file_atomic(path, text); }

}  // namespace rappids
