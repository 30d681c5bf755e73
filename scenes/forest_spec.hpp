#pragma once
// ForestSpec: everything that defines a family of procedural forests. A scene
// is (ForestSpec, seed) -> Forest through generate_forest (forest_generator.hpp).
//
// Geometry of the area (world frame W, z up, flight along +x):
//   the area is x in [0, length], y in [-width/2, width/2];
//   start = (0, 0, ground(0, 0) + flight_height): hovering at the forest's
//   entry edge; goal = (goal_distance, 0, ground(goal) + flight_height).
//   Around start and goal a vertical clearing cylinder of radius
//   clearing_radius (infinite in z) holds no shape at all.
// All random quantities are drawn uniformly from their Interval unless noted.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rappids {

/// A closed range [min, max] of reals; uniform draws use [min, max).
struct Interval {
  double min = 0.0;
  double max = 0.0;
};

/// A closed range [min, max] of integers; draws are uniform over it.
struct IntInterval {
  int min = 0;
  int max = 0;
};

/// What a scene of a spec costs, estimated from the spec alone (expected
/// values of the Poisson counts), so that validate() can refuse a scene
/// that would exhaust memory before anything is built.
struct SceneCost {
  double trees = 0;            ///< expected trees, density x area
  double bushes = 0;           ///< expected bushes
  double shapes = 0;           ///< trees x (1 + mean branches) + bushes: cones and spheres
  double ground_vertices = 0;  ///< rough ground height-field vertices (0 for flat ground)
  double bytes = 0;            ///< estimated peak memory of the built scene [bytes]

  /// Measured peak memory per shape (forest, ground truth grid, Embree BVH;
  /// 1e6 trees of 0..6 branches took over 6 GB) and per ground vertex (the
  /// 1e8-vertex ground took 4.7 GB) [bytes].
  static constexpr double kBytesPerShape = 1500.0;
  static constexpr double kBytesPerGroundVertex = 48.0;
  static constexpr double kMaxShapes = 1e6;          ///< expected shapes per scene
  static constexpr double kMaxGroundVertices = 2e7;  ///< height-field vertices
  static constexpr double kMaxBytes = 2e9;           ///< estimated bytes per scene
};

struct ForestSpec {
  // --- area -----------------------------------------------------------------
  double length = 40.0;         ///< extent of the area along +x, from x = 0 [m]
  double width = 20.0;          ///< extent along y, centred on y = 0 [m]
  double density = 0.1;         ///< rho: trees per m^2 (Poisson process), >= 0

  // --- trunks: one tapered, possibly leaning frustum per tree ---------------
  Interval trunk_radius{0.10, 0.25};  ///< radius at ground level (breast-height-like) [m]
  Interval trunk_height{8.0, 15.0};   ///< length of the trunk axis above ground [m]
  Interval taper{0.4, 0.7};           ///< top radius / ground radius, in (0, 1]
  double max_lean = 0.13962634015954636;  ///< max angle of the trunk axis from vertical [rad] (8 deg); lean is uniform in [0, max_lean], azimuth uniform
  double trunk_sink = 0.5;      ///< the trunk axis continues this far below the ground point (so rough ground never shows a gap) [m]

  // --- branches: thinner frustums starting on the trunk axis ----------------
  IntInterval branch_count{0, 6};     ///< branches per tree
  Interval branch_length{0.5, 2.0};   ///< length beyond the trunk surface [m]
  Interval branch_radius{0.02, 0.06}; ///< radius at the trunk [m] (clamped to 0.9 x the trunk radius there)
  Interval branch_taper{0.2, 0.6};    ///< tip radius / base radius, in (0, 1]
  Interval branch_height{0.8, 6.0};   ///< height of the branch root along the trunk axis above the ground point [m] (clamped to 0.9 x trunk height)
  Interval branch_elevation{-0.3, 0.8};  ///< angle of the branch above horizontal [rad], azimuth uniform

  // --- bushes: spheres, off by default ---------------------------------------
  double bush_density = 0.0;          ///< bushes per m^2 (Poisson); 0 = off; `scene --bushes` uses 0.05
  Interval bush_radius{0.3, 0.8};     ///< [m]
  double bush_lift = 0.5;             ///< centre height above the ground = bush_lift x radius, in [-1, 1]

  // --- ground ----------------------------------------------------------------
  bool rough_ground = false;          ///< false: flat plane z = 0; true: height field
  double ground_roughness = 0.1;      ///< RMS height of the rough ground [m], >= 0
  Interval ground_wavelength{2.0, 8.0};  ///< wavelengths of the rough ground's sinusoids [m]
  double ground_cell = 0.5;           ///< height-field grid spacing [m]
  double ground_margin = 5.0;         ///< the height field extends this far beyond the area [m]

  // --- start, goal, clearings ------------------------------------------------
  double clearing_radius = 2.0;       ///< no shape within this xy distance of start or goal [m], >= 0
  double flight_height = 1.0;         ///< start and goal height above the ground [m]
  double goal_distance = 30.0;        ///< goal x [m], in (0, length]

  /// Throws std::invalid_argument naming the first bad field and its value,
  /// e.g. "ForestSpec.density must be finite and >= 0, got -1".
  /// Also refuses a scene whose cost() exceeds a SceneCost limit, naming
  /// what was asked for and the limit.
  void validate() const;

  /// The scene's estimated cost (meaningful once the fields are valid).
  SceneCost cost() const;

  /// Named families: "sparse" (rho = 0.05), "medium" (0.1), "dense" (0.2);
  /// all other fields default. Unknown name -> std::invalid_argument listing
  /// the valid names.
  static ForestSpec preset(std::string_view name);
  static std::vector<std::string> preset_names();
};

}  // namespace rappids
