#include "bench/harness/episode_file.hpp"

#include "bench/harness/config_json.hpp"
#include "bench/harness/provenance.hpp"
#include "scenes/forest_spec_json.hpp"
#include "scenes/mesh_check.hpp"
#include "scenes/top_down_map.hpp"

namespace rappids {

nlohmann::json forest_json(const Forest& f) {
  nlohmann::json cones = nlohmann::json::array();
  for (const Cone& c : f.geometry.cones)
    cones.push_back({c.a.x(), c.a.y(), c.a.z(), c.b.x(), c.b.y(), c.b.z(), c.ra, c.rb});
  nlohmann::json spheres = nlohmann::json::array();
  for (const Sphere& s : f.geometry.spheres) spheres.push_back({s.center.x(), s.center.y(), s.center.z(), s.radius});
  nlohmann::json j = {{"cones_columns", {"ax", "ay", "az", "bx", "by", "bz", "ra", "rb"}},
          {"cones", cones},
          {"spheres_columns", {"x", "y", "z", "r"}},
          {"spheres", spheres},
          {"area_min", {f.mission.area_min.x(), f.mission.area_min.y()}},
          {"area_max", {f.mission.area_max.x(), f.mission.area_max.y()}},
          {"start", {f.mission.start.x(), f.mission.start.y(), f.mission.start.z()}},
          {"goal", {f.mission.goal.x(), f.mission.goal.y(), f.mission.goal.z()}}};
  if (!f.geometry.mesh.empty()) {
    nlohmann::json vertices = nlohmann::json::array(), triangles = nlohmann::json::array();
    for (const Eigen::Vector3d& v : f.geometry.mesh.vertices) {
      const Eigen::Vector3d r = v.cast<float>().cast<double>();
      vertices.push_back({r.x(), r.y(), r.z()});
    }
    for (const auto& t : f.geometry.mesh.triangles) triangles.push_back({t[0], t[1], t[2]});
    // Per triangle, its component's orientation (check_mesh): +1 / -1 a closed
    // solid (outward / inside out), 0 an open surface; plots fill solids by it.
    const MeshTopology topo = check_mesh(f.geometry.mesh, "scene mesh");
    nlohmann::json solid = nlohmann::json::array();
    for (const std::uint32_t c : topo.component) solid.push_back(topo.component_orientation[c]);
    j["mesh"] = {{"vertices", std::move(vertices)}, {"triangles", std::move(triangles)}, {"solid", std::move(solid)}};
  }
  return j;
}

EpisodeScene episode_scene_of(const SuiteSceneSet& set, std::uint64_t seed) {
  EpisodeScene scene{set.family, seed, set.spec, set.mesh};
  if (scene.mesh) scene.family = "mesh";
  return scene;
}

nlohmann::json episode_file_json(const std::string& command_line, const EpisodeScene& scene,
                                 const VariantSpec& variant, const EpisodeConfig& config, const Forest& forest,
                                 const nlohmann::json& episode) {
  nlohmann::json j;
  j["provenance"] = provenance(command_line);
  if (scene.mesh)
    j["scene"] = {{"family", "mesh"}, {"seed", scene.seed}, {"mesh", mesh_scene_spec_to_json(*scene.mesh)}};
  else
    j["scene"] = {{"family", scene.family}, {"seed", scene.seed}, {"spec", forest_spec_to_json(scene.spec)}};
  j["variant"] = to_json(variant);
  j["config"] = to_json(config);
  j["forest"] = forest_json(forest);
  j["episode"] = episode;
  return j;
}

void write_path_map_png(const std::filesystem::path& path, const Forest& forest,
                        const std::vector<FrameRecord>& frames, double clearing_radius) {
  std::vector<Eigen::Vector3d> p_W;
  p_W.reserve(frames.size());
  for (const FrameRecord& f : frames) p_W.push_back(f.p_WB_true);
  TopDownMapOptions options;
  options.clearing_radius = clearing_radius;
  TopDownMap map = top_down_map(forest, options);
  draw_path(map, p_W);
  write_map_png(map, path.string());
}

}  // namespace rappids
