// write_reports: the four report files, each written atomically.
#include <stdexcept>
#include <string>
#include <system_error>

#include "metrics/file_write.hpp"
#include "metrics/report.hpp"

namespace rappids {
namespace {

void write_atomically(const std::filesystem::path& path, const std::string& content) {
  try {
    write_file_atomic(path, content);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("write_reports: ") + e.what());
  }
}

}  // namespace

void write_reports(const std::filesystem::path& dir, const Summary& summary, const nlohmann::json& provenance,
                   const DifficultySummary* difficulty) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("write_reports: cannot create directory '" + dir.string() + "': " + ec.message());
  // Render everything first: a rendering error then leaves every old file intact.
  const std::string json_text = summary_to_json(summary, provenance).dump(2) + "\n";
  const std::string csv_text = summary_csv(summary, provenance);
  const std::string md_text = tables_markdown(summary, provenance, difficulty);
  const std::string tex_text = tables_latex(summary, provenance, difficulty);
  write_atomically(dir / "summary.json", json_text);
  write_atomically(dir / "summary.csv", csv_text);
  write_atomically(dir / "tables.md", md_text);
  write_atomically(dir / "tables.tex", tex_text);
}

}  // namespace rappids
