// `rappids-bench scene`: one scene (a forest of the options, or a scene of
// a suite's scene set, forest or mesh) exported: OBJ, top-down map PNG, and
// a JSON record of the resolved spec (or mesh spec) with provenance.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/cli/commands.hpp"
#include "bench/cli/scene_options.hpp"
#include "bench/harness/provenance.hpp"
#include "scenes/obj_export.hpp"
#include "scenes/top_down_map.hpp"

namespace rappids::cli {
namespace {

struct SceneOptions {
  SceneSelection scene;
  std::string out = "out/scene";
  bool no_obj = false;
  std::string command_line;
};

nlohmann::json vec3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

void run_scene(const SceneOptions& o) {
  // Resolve and validate everything before writing anything.
  const SelectedScene selected = o.scene.resolve();
  const Forest& forest = selected.forest;

  const std::filesystem::path dir(o.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + dir.string() + "': " + ec.message());

  nlohmann::json files = nlohmann::json::object();
  if (!o.no_obj) {
    write_obj(forest, (dir / "scene.obj").string());
    files["obj"] = "scene.obj";
  }
  TopDownMapOptions map_options;
  map_options.clearing_radius = selected.scene.clearing_radius();
  map_options.show_clearings = !selected.is_mesh();
  write_map_png(top_down_map(forest, map_options), (dir / "map.png").string());
  files["map"] = "map.png";

  nlohmann::json j = selected.to_json();
  j["command"] = "scene";
  j["scene"] = {{"tree_count", forest.trees.size()},
                {"cone_count", forest.geometry.cones.size()},
                {"bush_count", forest.geometry.spheres.size()},
                {"area_min", {forest.mission.area_min.x(), forest.mission.area_min.y()}},
                {"area_max", {forest.mission.area_max.x(), forest.mission.area_max.y()}},
                {"start", vec3(forest.mission.start)},
                {"goal", vec3(forest.mission.goal)}};
  if (selected.is_mesh()) j["scene"]["mesh_triangle_count"] = forest.geometry.mesh.triangles.size();
  j["files"] = files;
  j["provenance"] = provenance(o.command_line);
  write_text_file_atomic((dir / "scene.json").string(), j.dump(2) + "\n");
  std::cout << "scene: " << selected.name << " seed " << selected.seed << ": ";
  if (selected.is_mesh()) std::cout << forest.geometry.mesh.triangles.size() << " mesh triangles";
  else std::cout << forest.trees.size() << " trees, " << forest.geometry.spheres.size() << " bushes";
  std::cout << " -> " << dir.string() << "\n";
}


}  // namespace

void add_scene_command(CLI::App& app, const std::string& command_line) {
  auto opts = std::make_shared<SceneOptions>();
  auto* sub = app.add_subcommand("scene",
                                 "Generate one forest scene (or take one of a suite's scene sets, forest or mesh: "
                                 "--suite FILE --set NAME --seed N); write scene.obj, map.png and scene.json");
  add_scene_selection(sub, opts->scene);
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str()->check(kNotEmpty);
  sub->add_flag("--no-obj", opts->no_obj, "Do not write scene.obj");
  sub->callback([opts, &command_line] {
    opts->command_line = command_line;
    run_scene(*opts);
  });
}

}  // namespace rappids::cli
