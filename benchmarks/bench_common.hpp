// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

// Shared by the planning benchmarks (bench_planners, bench_objectives, bench_baselines): where the map comes
// from and with which parameters, the robot, the random problem set of paper Sec. IV-C (generated, verified,
// saved and reloaded), path metrics, the physical check of a path against the surfel map, and JSON helpers.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/scenes/scenes.hpp"

namespace ompl {
namespace geometric {
class PathGeometric;
}
}  // namespace ompl

namespace surfel_nav {
namespace bench {

// ------------------------------------------------------------------------------------------------------------
// Map source and parameters
// ------------------------------------------------------------------------------------------------------------

/// Command-line choice of the map: a cloud file or a built-in scene, and the map parameters.
struct MapOptions {
  std::string cloud;               ///< --cloud FILE (PCD / PLY)
  std::string scene;               ///< --scene NAME
  double terrain_m = 0.0;          ///< --terrain SIDE: the synthetic terrain over SIDE x SIDE m (terrain.hpp)
  double terrain_spacing_m = 0.5;  ///< --terrain-spacing
  double voxel_m = 0.0;            ///< --voxel: d_s; 0 = automatic from the cloud's density
  double radius_m = 0.0;           ///< --radius: r_s; 0 = automatic
  double robot_height_m = 0.0;     ///< --robot-height: > 0 sets the height and turns the body check on
  int threads = 0;                 ///< --threads: map build threads (0 = all cores)
  std::uint64_t scene_seed = 1;    ///< seed of the scene's noise (not of the planners)
};

/// Adds --cloud / --scene / --terrain (one of them required unless `required` is false), --voxel, --radius,
/// --robot-height and --threads.
void addMapOptions(CLI::App& app, MapOptions& opt, bool required = true);

/// The automatic map parameters for a cloud: r_s so that a disc of radius r_s holds about 20 points at the
/// cloud's density (never below the library's 0.6 m), d_s = r_s / 3 (never below 0.2 m; 0.2 / 0.6 is the
/// published configuration).
struct AutoParams {
  double density_pts_per_m2 = 0.0;  ///< points per occupied 2 m x 2 m cell, divided by 4 m^2
  double voxel_m = 0.2;
  double radius_m = 0.6;
};
AutoParams autoParams(const std::vector<Eigen::Vector3d>& points);

/// A map ready for planning, with what it was built from.
struct LoadedMap {
  std::string name;    ///< scene name or the cloud file's stem
  std::string source;  ///< "scene:NAME" or the file path
  bool is_scene = false;
  std::vector<Eigen::Vector3d> points;
  std::vector<SceneQuery> queries;  ///< the scene's own queries (empty for a cloud)
  AutoParams automatic;             ///< what the automatic rule chose (also when overridden)
  bool voxel_overridden = false, radius_overridden = false;
  RobotModel robot;        ///< the robot, adapted to the map (see robotFor)
  std::string robot_note;  ///< what was adapted and why
  std::shared_ptr<const SurfelMap> map;
  double build_s = 0.0;
  std::size_t traversable = 0;

  nlohmann::json describe() const;  ///< source, parameters, robot, sizes
};

/// The robot used on a map: RobotModel defaults; on "tunnel" and "pier" a 0.5 m body with the body check on (the
/// scenes' queries are built for it); --robot-height overrides. The critic ranges are the defaults at any r_s
/// (the height difference is the step across the fitted plane, HeightDiff::PlaneStep).
RobotModel robotFor(const std::string& map_name, double robot_height_m, std::string* note);

/// Loads or generates the cloud, picks parameters, builds the map. Prints one line to stderr.
LoadedMap loadMap(const MapOptions& opt);

// ------------------------------------------------------------------------------------------------------------
// Problems (paper Sec. IV-C)
// ------------------------------------------------------------------------------------------------------------

struct Problem {
  std::string name;  ///< "random_007" or the scene query's name
  Eigen::Vector4d start = Eigen::Vector4d::Zero(), goal = Eigen::Vector4d::Zero();  ///< x, y, z (elevated), yaw
  double distance_m = 0.0;       ///< 3-D Euclidean start-goal distance
  double verify_time_s = 0.0;    ///< time the verification run took to its first exact solution
  double verify_length_m = 0.0;  ///< length of that solution
};

struct ProblemOptions {
  std::size_t count = 100;
  double min_distance_m = 40.0, max_distance_m = 100.0;
  double verify_time_s = 60.0;
  std::string verify_planner = "PRMstar";
  std::uint64_t seed = 1;
  std::size_t max_attempts = 0;  ///< candidates verified at most (0: 20 x count)
  /// The hard set's classes (issue 11): "random" (the paper's), "long" and "scan" (random with their own
  /// distances), "multilevel" (start and goal at least kMultilevelDz apart in height: different levels),
  /// "pocket" (goals on solid ground, traversable ground of their region all round them at kSolidRadius,
  /// from which at most kPocketOpenness of kPocketRays horizontal rays run kPocketRadius over such ground:
  /// dead ends, strips, the corners of yards behind narrow openings).
  std::string problem_class = "random";
};

constexpr double kMultilevelDz = 1.5;
constexpr double kPocketRadius = 3.0;
constexpr double kPocketOpenness = 0.25;
constexpr int kPocketRays = 16;
constexpr double kSolidRadius = 0.3;

struct ProblemSet {
  std::string map_source;
  double voxel_m = 0.0, radius_m = 0.0;
  ProblemOptions options;
  double min_distance_m = 0.0, max_distance_m = 0.0;  ///< the range actually used (maybe scaled down)
  bool distance_scaled = false;
  std::string distance_note;
  std::size_t candidates = 0;       ///< start/goal pairs drawn
  std::size_t rejected_region = 0;  ///< start and goal in different connected regions (not verified)
  std::size_t rejected_snap = 0;    ///< start or goal refused by the planner (body collision, ...)
  std::size_t rejected_verify = 0;  ///< no exact solution within the verification time
  double generation_s = 0.0;
  std::vector<Problem> problems;
  /// Start on the largest connected region, goal on traversable ground of another (`count` of them when the
  /// map has such ground): queries the planner must refuse at once (bench_planners times the refusals).
  std::vector<Problem> unreachable;

  nlohmann::json toJson() const;
  static ProblemSet fromJson(const nlohmann::json& j);
};

/// Adds --problems N, --min-distance, --max-distance, --verify-time, --problems-file FILE.
void addProblemOptions(CLI::App& app, ProblemOptions& opt, std::string& problems_file);

/// Random start and goal on traversable surface, Euclidean distance in range (scaled down when the largest
/// connected region is smaller: the range is multiplied by 0.6 x its diagonal / max distance), same connected
/// region, kept when `verify_planner` with surfel sampling finds an exact solution within verify_time_s
/// (stopping at the first one), until `count` problems or `max_attempts` candidates.
ProblemSet generateProblems(const LoadedMap& m, const ProblemOptions& opt);

/// Loads `file` if it exists (checking it was made for this map and parameters), else generates and saves
/// it there; with an empty `file`, generates and saves to `default_file`.
ProblemSet loadOrGenerateProblems(const LoadedMap& m, const ProblemOptions& opt, const std::string& file,
                                  const std::string& default_file);

// ------------------------------------------------------------------------------------------------------------
// Paths
// ------------------------------------------------------------------------------------------------------------

/// States of an elevation-space path, densified along the terrain-following motions at the motion-check
/// resolution (as SurfelPlanner::plan() does).
std::vector<Eigen::Vector4d> densify(const SurfelPlanner& planner, const ompl::geometric::PathGeometric& path);

/// 3-D polyline length.
double polylineLength(const std::vector<Eigen::Vector4d>& states);

/// Result of checking a path against the surfel map.
struct PhysicalCheck {
  bool valid = false;
  /// "ok", "off_surface", "non_traversable (critics)", "body_collision", "layer_jump", "wrong_start", "wrong_goal"
  std::string reason;
  std::size_t index = 0;  ///< first failing state
};

/// Checks a path as a robot would drive it: each state (x, y, z_hint, yaw) is put on the surfel layer at x, y
/// nearest to z_hint (SurfelMap::surfaceNear within 1 m vertically), must be valid there for the robot
/// (SurfelValidityChecker: in a traversable surfel's volume, body check if enabled), consecutive layer heights
/// may differ by at most max_step + step x tan(max tilt), and the first / last surface points must be within
/// `end_tolerance_m` of the problem's start / goal (elevated positions).
/// With `track`, the z of the states is ignored: the first state is put on the layer nearest the start and each
/// next one on the layer nearest the previous surface point, as a robot following a height-less 2-D path stays
/// on the surface it drives on.
PhysicalCheck checkPhysical(const SurfelPlanner& planner, const std::vector<Eigen::Vector4d>& states,
                            const Eigen::Vector3d& start, const Eigen::Vector3d& goal, bool track = false,
                            double end_tolerance_m = 0.5);

// ------------------------------------------------------------------------------------------------------------
// Misc
// ------------------------------------------------------------------------------------------------------------

/// Machine, compiler and library versions.
nlohmann::json machineJson();

/// The fields every experiment's result JSON starts with: benchmark, command, machine, map.
nlohmann::json experimentJson(const std::string& benchmark, int argc, char** argv, const LoadedMap& m);

/// A problem set as a result file records it: its generation record without the problem list, and the
/// number of problems used (`count`).
nlohmann::json problemSummary(const ProblemSet& problems, std::size_t count);

/// Median of v (NaN for an empty vector; the mean of the middle two for an even count).
double median(std::vector<double> v);

/// A double, or null when not finite.
nlohmann::json numberOrNull(double v);

/// Writes JSON through a temporary file and a rename. Throws std::runtime_error.
void writeJson(const std::string& path, const nlohmann::json& j);

/// Writes text through a temporary file and a rename. Throws std::runtime_error.
void writeText(const std::string& path, const std::string& text);

/// Creates a directory (and parents). Throws std::runtime_error.
void makeDirs(const std::string& dir);

/// A file-name-safe version of s.
std::string slug(const std::string& s);

/// The command line, for the report.
std::string commandLine(int argc, char** argv);

/// Silences OMPL's console output below errors.
void quietOmpl();

}  // namespace bench
}  // namespace surfel_nav
