// Frames CSV, gzip-compressed with zlib: one row per frame of every episode.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>

#include <zlib.h>

#include "metrics/format_detail.hpp"
#include "metrics/records.hpp"

namespace rappids {
namespace {

// NaN -> empty cell (pandas reads NaN), +-inf -> "inf"/"-inf", else shortest round-trip.
void append_double(std::string& out, double x) { out += format_detail::shortest(x); }

void append_u64(std::string& out, std::uint64_t x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

// RFC 4180: quote a field that holds a comma, quote, CR or LF; double quotes.
void append_string(std::string& out, const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) {
    out += s;
    return;
  }
  out.push_back('"');
  for (char ch : s) {
    if (ch == '"') out.push_back('"');
    out.push_back(ch);
  }
  out.push_back('"');
}

void append_vec3(std::string& out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    if (i) out.push_back(',');
    append_double(out, v[i]);
  }
}

void append_row(std::string& out, const EpisodeRecord& e, const FrameRecord& f) {
  append_string(out, e.variant);
  out.push_back(',');
  append_string(out, e.scene_set);
  out.push_back(',');
  append_u64(out, e.scene_seed);
  out.push_back(',');
  append_u64(out, e.episode);
  out.push_back(',');
  append_double(out, f.t_s);
  out.push_back(',');
  append_vec3(out, f.p_WB_true);
  out.push_back(',');
  append_vec3(out, f.v_WB_true);
  out.push_back(',');
  append_vec3(out, f.p_WB_est);
  out.push_back(',');
  append_vec3(out, f.v_WB_est);
  out.push_back(',');
  append_double(out, f.latency_cpu_s);
  out.push_back(',');
  append_double(out, f.latency_wall_s);
  for (std::uint64_t c : {f.candidates_sampled, f.candidates_better, f.status.higher_cost,
                          f.status.input_infeasible, f.status.velocity_inadmissible,
                          f.status.in_collision, f.status.collision_free, f.pyramids_built}) {
    out.push_back(',');
    append_u64(out, c);
  }
  out += f.switched ? ",1," : ",0,";
  append_double(out, f.clearance_m);
  out.push_back(',');
  append_double(out, f.battery_V);
  out.push_back(',');
  append_double(out, f.k_V);
  out.push_back(',');
  append_double(out, f.k_M);
  out += f.planned ? ",1\n" : ",0\n";
}

// Owns a gzFile; closes it (discarding errors) unless close() was called.
class GzFile {
 public:
  explicit GzFile(const std::filesystem::path& path) : path_(path) {
    // Level 1: the main job's 318 MB of frames compress 5x faster than at
    // zlib's default 6 (3.9 s against 19.9 s, gzip(1) on the same text) for
    // an 8 % larger file (142 against 132 MB).
    f_ = gzopen(path.c_str(), "wb1");
    if (!f_) throw std::runtime_error("write_frames_csv_gz: cannot open '" + path.string() + "' for writing");
    gzbuffer(f_, 1 << 17);
  }
  GzFile(const GzFile&) = delete;
  GzFile& operator=(const GzFile&) = delete;
  ~GzFile() {
    if (f_) gzclose(f_);
  }
  void write(const std::string& s) {
    std::size_t done = 0;
    while (done < s.size()) {
      const auto chunk = static_cast<unsigned>(std::min<std::size_t>(s.size() - done, 1u << 30));
      if (gzwrite(f_, s.data() + done, chunk) != static_cast<int>(chunk)) {
        int err = 0;
        const char* msg = gzerror(f_, &err);
        throw std::runtime_error("write_frames_csv_gz: write to '" + path_.string() +
                                 "' failed: " + (msg ? msg : "unknown zlib error"));
      }
      done += chunk;
    }
  }
  void close() {
    const int rc = gzclose(f_);
    f_ = nullptr;
    if (rc != Z_OK) throw std::runtime_error("write_frames_csv_gz: closing '" + path_.string() + "' failed");
  }

 private:
  std::filesystem::path path_;
  gzFile f_ = nullptr;
};

}  // namespace

std::vector<std::string> frames_csv_columns() {
  return {"variant", "scene_set", "seed", "episode", "t_s",
          "p_WB_true_x", "p_WB_true_y", "p_WB_true_z",
          "v_WB_true_x", "v_WB_true_y", "v_WB_true_z",
          "p_WB_est_x", "p_WB_est_y", "p_WB_est_z",
          "v_WB_est_x", "v_WB_est_y", "v_WB_est_z",
          "latency_cpu_s", "latency_wall_s", "candidates_sampled", "candidates_better",
          "status_higher_cost", "status_input_infeasible", "status_velocity_inadmissible",
          "status_in_collision", "status_collision_free", "pyramids_built", "switched",
          "clearance_m", "battery_V", "k_V", "k_M", "planned"};
}

void write_frames_csv_gz(const std::filesystem::path& path, const std::vector<EpisodeRecord>& episodes) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  try {
    GzFile gz(tmp);
    std::string buf;
    const auto cols = frames_csv_columns();
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i) buf.push_back(',');
      buf += cols[i];
    }
    buf.push_back('\n');
    for (const auto& e : episodes) {
      for (const auto& f : e.frames) {
        append_row(buf, e, f);
        if (buf.size() >= (1u << 20)) {
          gz.write(buf);
          buf.clear();
        }
      }
    }
    gz.write(buf);
    gz.close();
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace rappids
