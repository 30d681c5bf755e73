// Frames CSV: gzip readable back with zlib's gzread, right rows and columns,
// values that read back exactly, RFC 4180 quoting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <zlib.h>

#include "metrics/records.hpp"

namespace rappids {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string gunzip_file(const std::filesystem::path& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("gzopen failed");
  std::string out;
  char buf[4096];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  gzclose(f);
  return out;
}

// Minimal RFC 4180 parser (quoted fields, doubled quotes, embedded newlines).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell.push_back('"');
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cell.push_back(ch);
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      row.push_back(cell);
      cell.clear();
    } else if (ch == '\n') {
      row.push_back(cell);
      cell.clear();
      rows.push_back(row);
      row.clear();
    } else {
      cell.push_back(ch);
    }
  }
  EXPECT_TRUE(row.empty() && cell.empty()) << "file does not end with a newline";
  return rows;
}

EpisodeRecord make_episode(const std::string& variant, std::uint64_t seed, std::uint64_t index, int frames) {
  EpisodeRecord e;
  e.variant = variant;
  e.scene_set = "dense";
  e.scene_seed = seed;
  e.episode = index;
  e.end = EpisodeEnd::kTimeout;
  for (int i = 0; i < frames; ++i) {
    FrameRecord f;
    f.t_s = 0.01 * i;
    f.p_WB_true = {0.1 * i, 1.0 / 3.0, 1.0};
    f.v_WB_true = {2.5, -0.125, 1e-17};
    f.p_WB_est = f.p_WB_true;
    f.v_WB_est = f.v_WB_true;
    f.planned = i % 2 == 0;
    f.latency_cpu_s = f.planned ? 1e-3 * (i + 1) / 7.0 : kNaN;
    f.candidates_sampled = f.planned ? 500 + static_cast<std::uint64_t>(i) : 0;
    f.status.collision_free = f.planned ? 3 : 0;
    f.candidates_better = f.status.collision_free;
    f.switched = i == 2;
    f.clearance_m = 2.0 - 0.1 * i;
    f.battery_V = 16.0;
    e.frames.push_back(f);
  }
  return e;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(FramesCsv, GzipReadableWithRightRowsAndValues) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "rappids_test_frames.csv.gz";
  const std::vector<EpisodeRecord> eps = {make_episode("plain", 11, 0, 3), make_episode("with,comma \"q\"", 12, 4, 4),
                                          make_episode("empty", 13, 5, 0)};
  write_frames_csv_gz(path, eps);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  {
    std::ifstream in(path, std::ios::binary);
    unsigned char magic[2] = {0, 0};
    in.read(reinterpret_cast<char*>(magic), 2);
    EXPECT_EQ(magic[0], 0x1f);
    EXPECT_EQ(magic[1], 0x8b);
  }
  const auto rows = parse_csv(gunzip_file(path));
  ASSERT_EQ(rows.size(), 1u + 3u + 4u);
  const auto& header = rows[0];
  EXPECT_EQ(header, frames_csv_columns());
  for (const auto& r : rows) EXPECT_EQ(r.size(), header.size());
  EXPECT_EQ(header[0], "variant");
  EXPECT_EQ(header[1], "scene_set");
  EXPECT_EQ(header[2], "seed");
  EXPECT_EQ(header[3], "episode");

  std::size_t row = 1;
  for (const auto& e : eps) {
    for (const auto& f : e.frames) {
      const auto& r = rows[row++];
      EXPECT_EQ(r[column(header, "variant")], e.variant);
      EXPECT_EQ(r[column(header, "seed")], std::to_string(e.scene_seed));
      EXPECT_EQ(r[column(header, "episode")], std::to_string(e.episode));
      // Shortest round-trip formatting reads back bit-exactly.
      EXPECT_EQ(std::strtod(r[column(header, "t_s")].c_str(), nullptr), f.t_s);
      EXPECT_EQ(std::strtod(r[column(header, "p_WB_true_y")].c_str(), nullptr), f.p_WB_true.y());
      EXPECT_EQ(std::strtod(r[column(header, "v_WB_true_z")].c_str(), nullptr), f.v_WB_true.z());
      EXPECT_EQ(std::strtod(r[column(header, "clearance_m")].c_str(), nullptr), f.clearance_m);
      if (f.planned) {
        EXPECT_EQ(std::strtod(r[column(header, "latency_cpu_s")].c_str(), nullptr), f.latency_cpu_s);
      } else {
        EXPECT_EQ(r[column(header, "latency_cpu_s")], "");  // NaN -> empty cell
      }
      EXPECT_EQ(r[column(header, "latency_wall_s")], "");
      EXPECT_EQ(r[column(header, "candidates_sampled")], std::to_string(f.candidates_sampled));
      EXPECT_EQ(r[column(header, "status_collision_free")], std::to_string(f.status.collision_free));
      EXPECT_EQ(r[column(header, "planned")], f.planned ? "1" : "0");
      EXPECT_EQ(r[column(header, "switched")], f.switched ? "1" : "0");
    }
  }
  std::filesystem::remove(path);
}

TEST(FramesCsv, SameInputSameBytesAndBadPathThrows) {
  const auto dir = std::filesystem::path(::testing::TempDir());
  const std::vector<EpisodeRecord> eps = {make_episode("a", 1, 0, 50)};
  write_frames_csv_gz(dir / "rappids_test_f1.csv.gz", eps);
  write_frames_csv_gz(dir / "rappids_test_f2.csv.gz", eps);
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(slurp(dir / "rappids_test_f1.csv.gz"), slurp(dir / "rappids_test_f2.csv.gz"));
  std::filesystem::remove(dir / "rappids_test_f1.csv.gz");
  std::filesystem::remove(dir / "rappids_test_f2.csv.gz");
  try {
    write_frames_csv_gz("/nonexistent-dir/frames.csv.gz", eps);
    ADD_FAILURE() << "no error for a bad path";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/frames.csv.gz"), std::string::npos);
  }
}

TEST(FramesCsv, HeaderOnlyForNoFrames) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "rappids_test_empty.csv.gz";
  write_frames_csv_gz(path, {});
  const auto rows = parse_csv(gunzip_file(path));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], frames_csv_columns());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rappids
