// `rappids-bench render`: depth images of one scene (a forest of the options,
// or a scene of a suite's scene set, forest or mesh) along the straight
// flight line (or along poses from a CSV file), as 16-bit PNGs in mm with
// false-colour previews and a render.json record (poses, camera, timing,
// provenance).

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "bench/cli/commands.hpp"
#include "bench/cli/scene_options.hpp"
#include "bench/harness/provenance.hpp"
#include "bench/harness/suite.hpp"
#include "scenes/check.hpp"
#include "scenes/depth_camera.hpp"
#include "scenes/ground_truth.hpp"
#include "scenes/embree_scene.hpp"
#include "scenes/forest_generator.hpp"
#include "scenes/forest_spec_json.hpp"
#include "scenes/png_io.hpp"
#include "scenes/random.hpp"

namespace rappids::cli {
namespace {

namespace fs = std::filesystem;

struct RenderOptions {
  SceneSelection scene;
  int line = 5;                  ///< frames along the start -> goal line
  std::string poses_file;        ///< CSV of body poses (instead of --line), see read_poses_csv
  std::string noise = "off";     ///< off | stereo
  int threads = 1;
  std::uint64_t noise_seed = 1;  ///< frame i's noise seed = derive_seed({noise_seed, i})
  std::string out = "out/render";
  bool no_preview = false;
  // The camera: a camera YAML (as a suite's episode.camera), then single options.
  std::string camera_file;
  std::optional<int> width, height;
  std::optional<double> fx, fy, cx, cy, min_range, max_range;
  // Poses near obstacles.
  double min_clearance = 0.3;    ///< [m] a body closer than this to a tree, bush or mesh is "near"
  std::string near_obstacle;     ///< skip | report; default skip for --line, report for --poses
  std::string command_line;      ///< for provenance
};

/// A body pose: position [m] and attitude R_WB, with the attitude as given.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::string given = "yaw";     ///< yaw | rpy | quaternion: the CSV's form
  Eigen::Isometry3d X_WB() const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q.toRotationMatrix();
    X.translation() = p;
    return X;
  }
  /// Roll, pitch, yaw (Z-Y-X: R = Rz(yaw) Ry(pitch) Rx(roll)) [rad].
  Eigen::Vector3d rpy() const {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
  }
};

Eigen::Quaterniond from_rpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// The largest |coordinate| of a pose [m]: far beyond any forest, and small
/// enough that rays stay within Embree's float precision.
constexpr double kMaxPoseCoordinate = 1e6;
/// The most frames one render writes (--line or poses).
constexpr int kMaxRenderFrames = 10000;

bool looks_numeric(const std::string& field) {
  return !field.empty() && (std::isdigit(static_cast<unsigned char>(field[0])) || field[0] == '-' ||
                            field[0] == '+' || field[0] == '.');
}

/// Reads body poses, one per line, in one of three forms (by field count):
///   x,y,z,yaw_rad                     level flight (roll = pitch = 0)
///   x,y,z,roll_rad,pitch_rad,yaw_rad  Z-Y-X Euler angles: R_WB = Rz(yaw) Ry(pitch) Rx(roll)
///   x,y,z,qw,qx,qy,qz                 unit quaternion of R_WB (|q| within 1e-6 of 1)
/// Blank lines and lines starting with '#' are skipped, as is a first line
/// that is a header (no field looks like a number, e.g. "x,y,z,yaw_rad").
/// Any other line that is not 4, 6 or 7 finite numbers, with |x|, |y|, |z|
/// <= kMaxPoseCoordinate, is an error naming the line.
std::vector<Pose> read_poses_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read poses file '" + path + "'");
  std::vector<Pose> poses;
  std::string line;
  int line_no = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(t);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(trim(f));
    double v[7];
    const std::size_t n = fields.size();
    bool ok = n == 4 || n == 6 || n == 7;
    for (std::size_t i = 0; ok && i < n; ++i) {
      try {
        std::size_t used = 0;
        v[i] = std::stod(fields[i], &used);
        ok = used == fields[i].size() && std::isfinite(v[i]);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      const bool header = first_content && (n == 4 || n == 6 || n == 7) &&
                          std::none_of(fields.begin(), fields.end(), looks_numeric);
      if (header) {  // a header line such as "x,y,z,yaw_rad"
        first_content = false;
        continue;
      }
      throw std::invalid_argument("poses file '" + path + "' line " + std::to_string(line_no) +
                                  ": expected 4, 6 or 7 finite numbers (x,y,z,yaw_rad | x,y,z,roll_rad,pitch_rad,"
                                  "yaw_rad | x,y,z,qw,qx,qy,qz), got \"" + t + "\"");
    }
    first_content = false;
    for (int i = 0; i < 3; ++i)
      if (std::abs(v[i]) > kMaxPoseCoordinate)
        throw std::invalid_argument("poses file '" + path + "' line " + std::to_string(line_no) + ": " + "xyz"[i] +
                                    " = " + fields[static_cast<std::size_t>(i)] + " is out of range (|" + "xyz"[i] +
                                    "| must be <= 1e6 m)");
    if (poses.size() >= static_cast<std::size_t>(kMaxRenderFrames))
      throw std::invalid_argument("poses file '" + path + "' holds more than " + std::to_string(kMaxRenderFrames) +
                                  " poses (the most one render writes)");
    Pose pose;
    pose.p = Eigen::Vector3d(v[0], v[1], v[2]);
    if (n == 4) {
      pose.q = from_rpy(0, 0, v[3]);
    } else if (n == 6) {
      pose.q = from_rpy(v[3], v[4], v[5]);
      pose.given = "rpy";
    } else {
      const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (!(std::abs(q.norm() - 1.0) <= 1e-6))
        throw std::invalid_argument("poses file '" + path + "' line " + std::to_string(line_no) +
                                    ": the quaternion (qw, qx, qy, qz) must have norm 1 (within 1e-6), got norm " +
                                    std::to_string(q.norm()));
      pose.q = q.normalized();
      pose.given = "quaternion";
    }
    poses.push_back(pose);
  }
  if (poses.empty()) throw std::invalid_argument("poses file '" + path + "' holds no poses");
  return poses;
}

/// `n` poses evenly spaced from start to goal (inclusive), 1 m above the
/// ground at each, yaw 0.
std::vector<Pose> line_poses(const Forest& forest, int n) {
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) {
    const double s = n == 1 ? 0.0 : static_cast<double>(i) / (n - 1);
    Pose pose;
    pose.p = forest.mission.start + s * (forest.mission.goal - forest.mission.start);
    pose.p.z() = forest.geometry.ground.height(pose.p.x(), pose.p.y()) + 1.0;
    poses.push_back(pose);
  }
  return poses;
}

/// The camera: defaults, then the camera file, then the single options
/// (a new width or height alone rescales fx, cx or fy, cy, as in suites).
DepthCameraSpec resolve_camera(const RenderOptions& o) {
  DepthCameraSpec cam = o.camera_file.empty() ? DepthCameraSpec{} : load_camera_file(o.camera_file);
  PinholeIntrinsics& K = cam.intrinsics;
  if (o.width) {
    const double scale = static_cast<double>(*o.width) / K.width;
    K.width = *o.width;
    if (!o.fx) K.fx *= scale;
    if (!o.cx) K.cx *= scale;
  }
  if (o.height) {
    const double scale = static_cast<double>(*o.height) / K.height;
    K.height = *o.height;
    if (!o.fy) K.fy *= scale;
    if (!o.cy) K.cy *= scale;
  }
  if (o.fx) K.fx = *o.fx;
  if (o.fy) K.fy = *o.fy;
  if (o.cx) K.cx = *o.cx;
  if (o.cy) K.cy = *o.cy;
  if (o.min_range) K.min_range = *o.min_range;
  if (o.max_range) K.max_range = *o.max_range;
  cam.noise.kind = DepthNoise::parse_kind(o.noise);
  cam.threads = o.threads;
  cam.validate();
  if (!(K.cx >= 0 && K.cx <= K.width)) check::fail("PinholeIntrinsics.cx", "must be in [0, width]", K.cx);
  if (!(K.cy >= 0 && K.cy <= K.height)) check::fail("PinholeIntrinsics.cy", "must be in [0, height]", K.cy);
  return cam;
}

/// Turbo-like colour map (polynomial fit of Google's Turbo), x in [0, 1].
void turbo(double x, std::uint8_t* rgb) {
  x = std::clamp(x, 0.0, 1.0);
  const double r = 0.13572138 + x * (4.61539260 + x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
  const double g = 0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
  const double b = 0.10667330 + x * (12.64194608 + x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
  rgb[0] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(r, 0.0, 1.0)));
  rgb[1] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(g, 0.0, 1.0)));
  rgb[2] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(b, 0.0, 1.0)));
}

/// False colour: near red, far blue, no return black.
void write_preview(const std::string& path, const DepthImage& img, const PinholeIntrinsics& K) {
  std::vector<std::uint8_t> rgb(img.mm.size() * 3, 0);
  const double lo = K.min_range * 1000.0, hi = K.max_range * 1000.0;
  for (std::size_t i = 0; i < img.mm.size(); ++i)
    if (img.mm[i] != 0) turbo(1.0 - (img.mm[i] - lo) / (hi - lo), &rgb[3 * i]);
  write_png_rgb8(path, img.width, img.height, rgb.data());
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json matrix4(const Eigen::Isometry3d& X) {
  nlohmann::json rows = nlohmann::json::array();
  // (+ 0.0 turns -0.0 into 0.0 for readability)
  for (int r = 0; r < 4; ++r) rows.push_back({X(r, 0) + 0.0, X(r, 1) + 0.0, X(r, 2) + 0.0, X(r, 3) + 0.0});
  return rows;
}

std::string frame_name(std::size_t i, const char* suffix) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "depth_%04zu%s.png", i, suffix);
  return buf;
}

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

void run_render(const RenderOptions& o) {
  // Resolve and validate everything before writing anything.
  std::vector<Pose> poses;
  if (!o.poses_file.empty()) poses = read_poses_csv(o.poses_file);
  const DepthCameraSpec cam_spec = resolve_camera(o);
  DepthCamera camera(cam_spec);  // validates
  const bool skip_near = (o.near_obstacle.empty() ? (o.poses_file.empty() ? "skip" : "report") : o.near_obstacle) == "skip";

  const auto t_build = std::chrono::steady_clock::now();
  const SelectedScene selected = o.scene.resolve();  // a forest of the options, or a suite's scene (forest or mesh)
  const Forest& forest = selected.forest;
  const double generate_ms = elapsed_ms(t_build);
  const auto t_bvh = std::chrono::steady_clock::now();
  const EmbreeDevice device;
  const EmbreeScene scene(forest.geometry, device);
  const double bvh_ms = elapsed_ms(t_bvh);
  const GroundTruth truth(forest.geometry);
  if (poses.empty()) poses = line_poses(forest, o.line);

  // Poses whose body is within min_clearance of a tree, bush or mesh.
  std::vector<double> clearance(poses.size());
  nlohmann::json near = nlohmann::json::array();
  std::size_t rendered_count = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    clearance[i] = truth.clearance_to_trees(poses[i].p);
    if (clearance[i] < o.min_clearance)
      near.push_back({{"index", i}, {"position", vec3(poses[i].p)}, {"clearance_m", clearance[i]},
                      {"skipped", skip_near}});
    else
      ++rendered_count;
  }
  if (skip_near && rendered_count == 0)
    throw std::invalid_argument("every pose lies within --min-clearance " + check::number(o.min_clearance) +
                                " m of an obstacle (nothing to render; --near-obstacle report renders them)");

  const fs::path dir(o.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + dir.string() + "': " + ec.message());

  nlohmann::json frames = nlohmann::json::array();
  std::vector<double> render_ms;
  DepthImage image;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const bool is_near = clearance[i] < o.min_clearance;
    if (is_near) {
      std::cerr << "render: pose " << i << " at (" << poses[i].p.x() << ", " << poses[i].p.y() << ", "
                << poses[i].p.z() << ") is " << clearance[i] << " m from an obstacle (< --min-clearance "
                << o.min_clearance << " m)" << (skip_near ? ": skipped" : "") << "\n";
      if (skip_near) continue;
    }
    const std::uint64_t frame_seed = derive_seed({o.noise_seed, static_cast<std::uint64_t>(i)});
    const auto t0 = std::chrono::steady_clock::now();
    camera.render(scene, poses[i].X_WB(), frame_seed, image);
    render_ms.push_back(elapsed_ms(t0));
    const std::string name = frame_name(i, "");
    write_png_gray16((dir / name).string(), image);
    const Eigen::Vector3d rpy = poses[i].rpy();
    nlohmann::json f = {{"index", i},
                        {"file", name},
                        {"position", vec3(poses[i].p)},
                        {"yaw_rad", rpy.z()},
                        {"roll_rad", rpy.x()},
                        {"pitch_rad", rpy.y()},
                        {"q_WB", {poses[i].q.w(), poses[i].q.x(), poses[i].q.y(), poses[i].q.z()}},
                        {"attitude_given_as", poses[i].given},
                        {"X_WB", matrix4(poses[i].X_WB())},
                        {"clearance_m", clearance[i]},
                        {"near_obstacle", is_near},
                        {"frame_seed", frame_seed},
                        {"render_ms", render_ms.back()},
                        {"returns", std::count_if(image.mm.begin(), image.mm.end(), [](std::uint16_t v) { return v != 0; })}};
    if (!o.no_preview) {
      const std::string preview = frame_name(i, "_preview");
      write_preview((dir / preview).string(), image, cam_spec.intrinsics);
      f["preview"] = preview;
    }
    frames.push_back(f);
  }

  std::vector<double> sorted = render_ms;
  std::sort(sorted.begin(), sorted.end());
  const PinholeIntrinsics& K = cam_spec.intrinsics;
  nlohmann::json j;
  j["command"] = "render";
  j["scene"] = selected.to_json();
  j["scene"]["tree_count"] = forest.trees.size();
  j["scene"]["cone_count"] = forest.geometry.cones.size();
  j["scene"]["bush_count"] = forest.geometry.spheres.size();
  j["scene"]["start"] = vec3(forest.mission.start);
  j["scene"]["goal"] = vec3(forest.mission.goal);
  if (selected.is_mesh()) j["scene"]["mesh_triangle_count"] = forest.geometry.mesh.triangles.size();
  j["camera"] = {{"width", K.width},
                 {"height", K.height},
                 {"fx", K.fx},
                 {"fy", K.fy},
                 {"cx", K.cx},
                 {"cy", K.cy},
                 {"min_range_m", K.min_range},
                 {"max_range_m", K.max_range},
                 {"X_BC", matrix4(cam_spec.X_BC)},
                 {"depth", "z-depth, uint16 mm, 0 = no return"},
                 {"noise",
                  {{"kind", DepthNoise::kind_name(cam_spec.noise.kind)},
                   {"sigma_disparity_px", cam_spec.noise.sigma_disparity_px},
                   {"baseline_m", cam_spec.noise.baseline_m},
                   {"dropout_probability", cam_spec.noise.dropout_probability},
                   {"noise_seed", o.noise_seed}}},
                 {"threads", cam_spec.threads}};
  if (!o.camera_file.empty()) j["camera"]["file"] = o.camera_file;
  j["poses_source"] = o.poses_file.empty() ? "line" : o.poses_file;
  j["near_obstacle"] = {{"min_clearance_m", o.min_clearance},
                        {"policy", skip_near ? "skip" : "report"},
                        {"poses", near}};
  j["frames"] = frames;
  j["timing"] = {{"generate_forest_ms", generate_ms},
                 {"build_bvh_ms", bvh_ms},
                 {"render_ms_total", std::accumulate(render_ms.begin(), render_ms.end(), 0.0)},
                 {"render_ms_median", sorted[sorted.size() / 2]},
                 {"render_ms_min", sorted.front()},
                 {"render_ms_max", sorted.back()}};
  j["provenance"] = provenance(o.command_line);
  j["provenance"]["embree_version"] = device.embree_version();
  j["provenance"]["embree_config"] = device.config();
  j["provenance"]["cone_kernel_isa"] = scene.kernel_isa();
  write_text_file_atomic((dir / "render.json").string(), j.dump(2) + "\n");
  std::cout << "render: " << frames.size() << " frames of " << selected.name << " seed " << selected.seed << " (";
  if (selected.is_mesh()) std::cout << forest.geometry.mesh.triangles.size() << " mesh triangles)";
  else std::cout << forest.trees.size() << " trees)";
  if (!near.empty()) std::cout << ", " << near.size() << " poses near an obstacle" << (skip_near ? " skipped" : "");
  std::cout << ", median " << sorted[sorted.size() / 2] << " ms/frame -> " << dir.string() << "\n";
}

}  // namespace

void add_render_command(CLI::App& app, const std::string& command_line) {
  auto opts = std::make_shared<RenderOptions>();
  auto* sub = app.add_subcommand(
      "render", "Render depth images (16-bit PNG, z-depth in mm) of one scene; write DIR/depth_NNNN.png, "
                "previews and DIR/render.json");
  add_scene_selection(sub, opts->scene);
  auto* line = sub->add_option("--line", opts->line, "Number of frames along the start -> goal line, 1 m above ground, yaw 0")
                   ->check(CLI::Range(1, kMaxRenderFrames))
                   ->capture_default_str();
  auto* poses = sub->add_option("--poses", opts->poses_file,
                                "CSV file of body poses, one per line: x,y,z,yaw_rad | x,y,z,roll_rad,pitch_rad,yaw_rad "
                                "(R_WB = Rz(yaw) Ry(pitch) Rx(roll)) | x,y,z,qw,qx,qy,qz")
                    ->check(CLI::ExistingFile);
  line->excludes(poses);
  sub->add_option("--camera", opts->camera_file,
                  "Camera YAML: the keys of a suite's episode.camera (width, height, fx, fy, cx, cy, min_range, "
                  "max_range, noise, ...), at the top level or under `camera:`")
      ->check(CLI::ExistingFile);
  sub->add_option("--width", opts->width, "Image width [px] (alone: fx, cx rescale, keeping the field of view)")
      ->check(CLI::Range(1, 16384));
  sub->add_option("--height", opts->height, "Image height [px] (alone: fy, cy rescale)")->check(CLI::Range(1, 16384));
  sub->add_option("--fx", opts->fx, "Focal length x [px]");
  sub->add_option("--fy", opts->fy, "Focal length y [px]");
  sub->add_option("--cx", opts->cx, "Principal point x [px]");
  sub->add_option("--cy", opts->cy, "Principal point y [px]");
  sub->add_option("--min-range", opts->min_range, "Nearest reported z-depth [m]");
  sub->add_option("--max-range", opts->max_range, "Farthest reported z-depth [m] (<= 65.535)");
  sub->add_option("--min-clearance", opts->min_clearance,
                  "A pose whose body is closer than this to a tree, bush or mesh is near an obstacle [m]")
      ->check(CLI::Range(0.0, 1e3))
      ->capture_default_str();
  sub->add_option("--near-obstacle", opts->near_obstacle,
                  "skip: do not render poses near an obstacle (default for --line); report: render them and flag "
                  "them (default for --poses). Both list them in render.json and on stderr")
      ->check(CLI::IsMember({"skip", "report"}));
  sub->add_option("--noise", opts->noise, "Depth noise model")->check(CLI::IsMember({"off", "stereo"}))->capture_default_str();
  sub->add_option("--threads", opts->threads, "Render threads")->check(CLI::Range(1, 256))->capture_default_str();
  sub->add_option("--noise-seed", opts->noise_seed, "Seed of the depth noise (frame i uses derive_seed({seed, i}))")
      ->capture_default_str();
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str()->check(kNotEmpty);
  sub->add_flag("--no-preview", opts->no_preview, "Do not write the false-colour depth_NNNN_preview.png files");
  sub->callback([opts, &command_line] {
    opts->command_line = command_line;
    run_render(*opts);
  });
}

}  // namespace rappids::cli
