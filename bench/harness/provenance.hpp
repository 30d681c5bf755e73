#pragma once
// Where a result came from: recorded in every result file.
#include <string>

#include <nlohmann/json.hpp>

namespace rappids {

/// {git_commit, compiler, compiler_flags, build_type, host, cpu, time_utc,
/// command} of this process. `command` is the command line or a label.
nlohmann::json provenance(const std::string& command);

/// "YYYY-MM-DDTHH:MM:SSZ" now.
std::string utc_now_iso8601();
/// The host name, or "unknown".
std::string host_name();
/// The CPU model name from /proc/cpuinfo, or "unknown".
std::string cpu_model();

/// Writes `text` to `path` atomically (metrics/file_write.hpp: an unnamed
/// file, then a rename), so an existing file is never left half-written and
/// a kill leaves no temporary file. Throws std::runtime_error naming the path
/// and the cause.
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace rappids
