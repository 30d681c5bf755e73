#include "scenes/mesh_scene.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "scenes/check.hpp"
#include "scenes/ground_truth.hpp"

namespace rappids {
namespace {

std::string point_text(const Eigen::Vector3d& v) {
  std::string out = "(";  // appended (GCC 12's -Wrestrict misreads "(" + std::string)
  out.append(check::number(v.x())).append(", ").append(check::number(v.y())).append(", ");
  out.append(check::number(v.z())).push_back(')');
  return out;
}

void check_point(const std::string& field, const Eigen::Vector3d& p) {
  for (int k = 0; k < 3; ++k) check::in_range(field + "[" + std::to_string(k) + "]", p[k], -1e6, 1e6);
}

}  // namespace

void MeshSceneSpec::validate() const {
  if (path.empty()) check::fail_text("MeshSceneSpec.path", "must name a mesh file or directory", check::quoted(path));
  import.validate();
  check::in_range("MeshSceneSpec.ground_z", ground_z, -1e6, 1e6);
  check::in_range("MeshSceneSpec.area_margin", area_margin, 0.0, 1e4);
  check::require(!missions.empty() && missions.size() <= kMaxMissions, "MeshSceneSpec.missions",
                 "must hold 1 to " + check::number(kMaxMissions) + " start/goal pairs", missions.size());
  for (std::size_t i = 0; i < missions.size(); ++i) {
    const std::string m = check::indexed("MeshSceneSpec.missions", i);
    check_point(m + ".start", missions[i].start);
    check_point(m + ".goal", missions[i].goal);
    if (missions[i].start.z() <= ground_z)
      check::fail(m + ".start[2]", "must be above the ground (ground_z = " + check::number(ground_z) + ")",
                  missions[i].start.z());
    if (missions[i].goal.z() <= ground_z)
      check::fail(m + ".goal[2]", "must be above the ground (ground_z = " + check::number(ground_z) + ")",
                  missions[i].goal.z());
    if (!((missions[i].goal - missions[i].start).norm() > 0.0))
      check::fail_text(m + ".goal", "must differ from " + m + ".start", point_text(missions[i].goal));
  }
}

std::vector<std::string> mesh_scene_files(const MeshSceneSpec& spec) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(spec.path, ec);
  if (ec || !fs::exists(status))
    throw std::invalid_argument("MeshSceneSpec.path '" + spec.path + "' does not exist");
  if (!fs::is_directory(status)) {
    if (!mesh_format_supported(spec.path))
      throw std::invalid_argument("MeshSceneSpec.path '" + spec.path +
                                  "': the format of its extension is not supported by Assimp");
    return {spec.path};
  }
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(spec.path, ec)) {
    if (!e.is_regular_file() || !mesh_format_supported(e.path().string())) continue;
    files.push_back(e.path().string());
    if (files.size() > MeshSceneSpec::kMaxFiles)
      throw std::invalid_argument("MeshSceneSpec.path '" + spec.path + "' holds more than " +
                                  std::to_string(MeshSceneSpec::kMaxFiles) + " mesh files");
  }
  if (ec) throw std::invalid_argument("MeshSceneSpec.path '" + spec.path + "' cannot be listed: " + ec.message());
  if (files.empty())
    throw std::invalid_argument("MeshSceneSpec.path '" + spec.path + "' is a directory without mesh files");
  std::sort(files.begin(), files.end());
  return files;
}

std::size_t mesh_scene_count(const MeshSceneSpec& spec) { return mesh_scene_files(spec).size() * spec.missions.size(); }

namespace {

/// The scene of `mesh` (read from `file`) with mission `mi`, without checks.
Forest assemble(const MeshSceneSpec& spec, TriangleMesh mesh, std::size_t mi) {
  const MeshMission& mm = spec.missions[mi];
  Forest f;
  f.geometry.mesh = std::move(mesh);
  f.geometry.ground.z0 = spec.ground_z;
  f.mission.ground = f.geometry.ground;
  f.mission.start = mm.start;
  f.mission.goal = mm.goal;
  Eigen::Vector2d lo = mm.start.head<2>().cwiseMin(mm.goal.head<2>());
  Eigen::Vector2d hi = mm.start.head<2>().cwiseMax(mm.goal.head<2>());
  for (const Eigen::Vector3d& v : f.geometry.mesh.vertices) {
    lo = lo.cwiseMin(v.head<2>());
    hi = hi.cwiseMax(v.head<2>());
  }
  f.mission.area_min = lo.array() - spec.area_margin;
  f.mission.area_max = hi.array() + spec.area_margin;
  for (int k = 0; k < 2; ++k)  // a degenerate extent (margin 0, everything on a line)
    if (!(f.mission.area_min[k] < f.mission.area_max[k])) f.mission.area_max[k] = f.mission.area_min[k] + 1.0;
  return f;
}

/// Checks the mesh of `file` (check_mesh) and that missions [m0, m1) start
/// and end outside it; errors name the file.
void check_missions(const MeshSceneSpec& spec, const std::string& file, const SceneGeometry& geometry,
                    std::size_t m0, std::size_t m1) {
  try {
    const GroundTruth truth(geometry);
    for (std::size_t mi = m0; mi < m1; ++mi) {
      const std::string m = check::indexed("MeshSceneSpec.missions", mi);
      const MeshMission& mm = spec.missions[mi];
      for (const auto& [what, p] : {std::pair<const char*, Eigen::Vector3d>{"start", mm.start}, {"goal", mm.goal}}) {
        const NearestSurface s = truth.nearest(p);
        if (s.distance <= 0.0)
          throw std::invalid_argument(m + "." + what + " " + point_text(p) + " is inside or on " +
                                      (s.kind == SurfaceKind::kMesh ? "the mesh" : "the ground"));
      }
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("mesh scene '" + file + "': " + e.what());
  }
}

TriangleMesh import_named(const MeshSceneSpec& spec, const std::string& file) {
  return import_mesh(file, spec.import);  // its errors name the file
}

}  // namespace

Forest load_mesh_scene(const MeshSceneSpec& spec, std::size_t index) {
  spec.validate();
  const std::vector<std::string> files = mesh_scene_files(spec);
  const std::size_t n = files.size() * spec.missions.size();
  if (index >= n)
    throw std::invalid_argument("mesh scene index " + std::to_string(index) + " >= scene count " + std::to_string(n));
  const std::string& file = files[index / spec.missions.size()];
  const std::size_t mi = index % spec.missions.size();
  Forest f = assemble(spec, import_named(spec, file), mi);
  check_missions(spec, file, f.geometry, mi, mi + 1);
  return f;
}

std::size_t validate_mesh_scenes(const MeshSceneSpec& spec) {
  spec.validate();
  const std::vector<std::string> files = mesh_scene_files(spec);
  for (const std::string& file : files) {
    const Forest f = assemble(spec, import_named(spec, file), 0);
    check_missions(spec, file, f.geometry, 0, spec.missions.size());
  }
  return files.size() * spec.missions.size();
}

nlohmann::json mesh_scene_spec_to_json(const MeshSceneSpec& spec) {
  nlohmann::json missions = nlohmann::json::array();
  for (const MeshMission& m : spec.missions)
    missions.push_back({{"start", {m.start.x(), m.start.y(), m.start.z()}}, {"goal", {m.goal.x(), m.goal.y(), m.goal.z()}}});
  nlohmann::json files = nlohmann::json::array();
  std::error_code ec;
  if (std::filesystem::exists(spec.path, ec)) {
    try {
      for (const std::string& f : mesh_scene_files(spec)) files.push_back(std::filesystem::path(f).filename().string());
    } catch (const std::invalid_argument&) {
    }
  }
  return {{"path", spec.path},         {"unit_m", spec.import.unit_m}, {"up", to_string(spec.import.up)},
          {"ground_z", spec.ground_z}, {"area_margin", spec.area_margin}, {"missions", missions},
          {"files", files}};
}

}  // namespace rappids
