// write_reports: the four report files, each written atomically.
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "metrics/report.hpp"

namespace rappids {
namespace {

void write_atomically(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("write_reports: cannot open '" + tmp.string() + "' for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("write_reports: writing '" + tmp.string() + "' failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("write_reports: cannot rename '" + tmp.string() + "' to '" + path.string() +
                             "': " + ec.message());
  }
}

}  // namespace

void write_reports(const std::filesystem::path& dir, const Summary& summary, const nlohmann::json& provenance) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("write_reports: cannot create directory '" + dir.string() + "': " + ec.message());
  // Render everything first: a rendering error then leaves every old file intact.
  const std::string json_text = summary_to_json(summary, provenance).dump(2) + "\n";
  const std::string csv_text = summary_csv(summary, provenance);
  const std::string md_text = tables_markdown(summary, provenance);
  const std::string tex_text = tables_latex(summary, provenance);
  write_atomically(dir / "summary.json", json_text);
  write_atomically(dir / "summary.csv", csv_text);
  write_atomically(dir / "tables.md", md_text);
  write_atomically(dir / "tables.tex", tex_text);
}

}  // namespace rappids
