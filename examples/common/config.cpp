// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "config.hpp"

#include <surfel_nav/errors.hpp>
#include <surfel_nav/ompl/surfel_cost_objective.hpp>
#include <surfel_nav/version.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

#include "cli.hpp"

namespace surfel_nav::tools {
namespace {

using Json = nlohmann::ordered_json;

/// A value that does not fit its key; the reader adds file, line and key.
struct BadValue {
  std::string what;
};

enum class Check { Finite, Positive, NonNegative, OpenUnit };

std::string formatDouble(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back to the same double
  return std::string(buf, r.ptr);
}

double readDouble(const std::string& s, Check check, const std::string& unit) {
  double v = 0.0;
  try {
    v = parseDouble(s, "");
  } catch (const UsageError&) {
    throw BadValue{"expected a number" + (unit.empty() ? std::string() : " [" + unit + "]") + ", got '" + s + "'"};
  }
  switch (check) {
    case Check::Finite: break;
    case Check::Positive:
      if (!(v > 0.0)) throw BadValue{"must be > 0, got " + s};
      break;
    case Check::NonNegative:
      if (v < 0.0) throw BadValue{"must be >= 0, got " + s};
      break;
    case Check::OpenUnit:
      if (!(v > 0.0 && v < 1.0)) throw BadValue{"must be in (0, 1), got " + s};
      break;
  }
  return v;
}

long long readInteger(const std::string& s, long long min, long long max) {
  long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw BadValue{"expected an integer, got '" + s + "'"};
  if (v < min || v > max)
    throw BadValue{(max >= 1000000000 ? "must be >= " + std::to_string(min)
                                      : "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]") +
                   ", got " + s};
  return v;
}

bool readBool(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  throw BadValue{"expected true or false, got '" + s + "'"};
}

/// One configuration key: where it lives in ToolConfig, how it is read, printed and written as JSON.
struct Field {
  std::string key;   ///< dotted path, e.g. "map.sampling_voxel_m"
  std::string doc;   ///< unit and meaning (a comment in the printed file)
  bool map_build;    ///< affects the map build (written to map.json)
  std::function<std::string(ToolConfig&)> text;
  std::function<Json(ToolConfig&)> json;
  std::function<void(ToolConfig&, const std::string&)> set;
};

template <class T>
using Ref = T& (*)(ToolConfig&);

Field num(std::string key, std::string unit, std::string doc, Ref<double> ref, Check check, bool map_build) {
  return {std::move(key), std::move(doc), map_build, [ref](ToolConfig& c) { return formatDouble(ref(c)); },
          [ref](ToolConfig& c) { return Json(ref(c)); },
          [ref, check, unit](ToolConfig& c, const std::string& s) { ref(c) = readDouble(s, check, unit); }};
}

Field integer(std::string key, std::string doc, Ref<int> ref, int min, bool map_build) {
  return {std::move(key), std::move(doc), map_build, [ref](ToolConfig& c) { return std::to_string(ref(c)); },
          [ref](ToolConfig& c) { return Json(ref(c)); },
          [ref, min](ToolConfig& c, const std::string& s) {
            ref(c) = static_cast<int>(readInteger(s, min, 1000000000));
          }};
}

Field bytes(std::string key, std::string doc, Ref<std::size_t> ref, bool map_build) {
  return {std::move(key), std::move(doc), map_build, [ref](ToolConfig& c) { return std::to_string(ref(c)); },
          [ref](ToolConfig& c) { return Json(ref(c)); },
          [ref](ToolConfig& c, const std::string& s) {
            ref(c) = static_cast<std::size_t>(readInteger(s, 0, std::numeric_limits<long long>::max()));
          }};
}

Field flag(std::string key, std::string doc, Ref<bool> ref, bool map_build) {
  return {std::move(key), std::move(doc), map_build, [ref](ToolConfig& c) { return ref(c) ? "true" : "false"; },
          [ref](ToolConfig& c) { return Json(ref(c)); },
          [ref](ToolConfig& c, const std::string& s) { ref(c) = readBool(s); }};
}

Field choice(std::string key, std::string doc, std::function<std::string(ToolConfig&)> get,
             std::function<void(ToolConfig&, const std::string&)> set, bool map_build) {
  return {std::move(key), std::move(doc), map_build, get, [get](ToolConfig& c) { return Json(get(c)); },
          [set](ToolConfig& c, const std::string& s) {
            try {
              set(c, s);
            } catch (const std::exception& e) {
              throw BadValue{e.what()};
            }
          }};
}

/// Comments printed above a section header.
const std::vector<std::pair<std::string, std::string>>& sectionDocs() {
  static const std::vector<std::pair<std::string, std::string>> docs = {
      {"map",
       "How the surfel map is built from the point cloud (paper Sec. III-A). The map's critic ranges, weights and "
       "elevation d_e are the robot's (robot.critics, robot.elevation_m), so map and robot always agree. Tune "
       "sampling_voxel_m and neighbor_radius_m to the cloud's density: r_s should hold well over min_neighbors "
       "points (density x pi r_s^2); the defaults suit clouds of 100 points/m^2 and more."},
      {"map.preprocess", "Optional clean-up of the raw cloud before the surfels are built."},
      {"robot",
       "The robot: kinematics, body, and which ground it accepts. Lengths in metres. The same map serves any "
       "robot with the same elevation_m: surfel_nav_plan --map re-judges every surfel by these critics."},
      {"robot.critics",
       "Cost critics (paper eqs. 2-6). Each critic is measured on the cloud points within neighbor_radius_m of a "
       "surfel. A surfel whose critic leaves [min, max] is non-traversable (cost M, red in the pictures); "
       "otherwise its cost is M x the weighted mean of the critics, each scaled to [0, 1] by its range."},
      {"robot.critics.tilt_deg",
       "t_s [deg]: slope of the ground, the larger of the surfel's roll and pitch (eq. 2). max is the steepest "
       "slope the robot may climb, cross or descend. Default [0, 20]."},
      {"robot.critics.roughness_m",
       "pd_s [m]: roughness, the mean distance of the points from the surfel's plane (eq. 3): gravel, grass "
       "and rubble score high, asphalt near 0. Default [0, 0.08]."},
      {"robot.critics.height_diff_m",
       "hd_s [m]: highest minus lowest point within r_s (eq. 4): kerbs, steps, edges of a drop. max is about "
       "the largest step the chassis can take inside one neighbourhood. Default [0, 0.5]."},
      {"robot.critics.clearance_m",
       "gc_s [m]: how far the highest point rises above the surfel's plane (eq. 5): rocks or stumps that would "
       "hit the underside. max is the robot's ground clearance (also the bottom of the body box). "
       "Default [0, 0.2]."},
      {"planner", "The OMPL planning query (surfel_nav_plan only)."},
  };
  return docs;
}

std::string toLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}


const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> f;
    // ---- map
    f.push_back(num("map.sampling_voxel_m", "m",
                    "d_s [m]: voxel size of the uniform sampling that places the surfel centres, about "
                    "their spacing. Default 0.2.",
                    [](ToolConfig& c) -> double& { return c.map.sampling_voxel_m; }, Check::Positive, true));
    f.push_back(num("map.neighbor_radius_m", "m",
                    "r_s [m]: radius around each surfel centre whose cloud points fit its plane and give its critics. "
                    "Default 0.6 (3 d_s, the published configuration).",
                    [](ToolConfig& c) -> double& { return c.map.neighbor_radius_m; }, Check::Positive, true));
    f.push_back(num("map.disc_radius_m", "m", "Surfel disc radius [m]; <= 0 means d_s / 2 (the paper's choice). Default 0.",
                    [](ToolConfig& c) -> double& { return c.map.disc_radius_m; }, Check::Finite, true));
    f.push_back(integer("map.min_neighbors",
                        "Fewest cloud points within r_s for a surfel to get a plane (>= 3); fewer and the surfel is "
                        "non-traversable (too few points). Default 8.",
                        [](ToolConfig& c) -> int& { return c.map.min_neighbors; }, 3, true));
    f.push_back(choice(
        "map.plane_fit", "Plane fit of each neighbourhood: ransac (the paper's, refined by least squares) or pca. Default ransac.",
        [](ToolConfig& c) { return std::string(c.map.plane_fit == PlaneFit::Pca ? "pca" : "ransac"); },
        [](ToolConfig& c, const std::string& s) {
          const std::string l = toLower(s);
          if (l == "ransac")
            c.map.plane_fit = PlaneFit::Ransac;
          else if (l == "pca")
            c.map.plane_fit = PlaneFit::Pca;
          else
            throw std::runtime_error("expected ransac or pca, got '" + s + "'");
        },
        true));
    f.push_back(num("map.layer_gap_m", "m",
                    "Vertical gap that separates two surfaces over the same x, y [m]: points under a surfel's own "
                    "surface across a wider empty gap (a slab's underside, the road under a deck) leave its fit and "
                    "critics; material above it across such a gap is a ceiling (robot.height_m). Default 0.08.",
                    [](ToolConfig& c) -> double& { return c.map.layer_gap_m; }, Check::Positive, true));
    f.push_back(choice(
        "map.height_diff",
        "What the height-difference critic measures: plane_step (the step across the fitted plane, the same at any "
        "r_s and slope) or z_range (the paper's eq. 4, max z - min z, which grows with r_s on a slope). Default "
        "plane_step.",
        [](ToolConfig& c) { return std::string(c.map.height_diff == HeightDiff::ZRange ? "z_range" : "plane_step"); },
        [](ToolConfig& c, const std::string& s) {
          const std::string l = toLower(s);
          if (l == "plane_step")
            c.map.height_diff = HeightDiff::PlaneStep;
          else if (l == "z_range")
            c.map.height_diff = HeightDiff::ZRange;
          else
            throw std::runtime_error("expected plane_step or z_range, got '" + s + "'");
        },
        true));
    f.push_back(num("map.ransac_threshold_m", "m", "RANSAC inlier threshold, point-to-plane distance [m]. Default 0.05.",
                    [](ToolConfig& c) -> double& { return c.map.ransac_threshold_m; }, Check::Positive, true));
    f.push_back(integer("map.ransac_max_iterations",
                        "RANSAC iterations at most (it stops earlier once ransac_confidence is reached). Default 64.",
                        [](ToolConfig& c) -> int& { return c.map.ransac_max_iterations; }, 1, true));
    f.push_back(num("map.ransac_confidence", "", "RANSAC stopping confidence, in (0, 1). Default 0.999.",
                    [](ToolConfig& c) -> double& { return c.map.ransac_confidence; }, Check::OpenUnit, true));
    f.push_back(num("map.waffle_step_m", "m",
                    "s_size [m]: step between the stacked discs of the 'waffle' occupancy volume. Default 0.05.",
                    [](ToolConfig& c) -> double& { return c.map.waffle_step_m; }, Check::Positive, true));
    f.push_back(num("map.volume_thickness_m", "m",
                    "Thickness of a surfel's occupancy volume along its normal, centred on the elevated surfel [m]: "
                    "how far above or below the surface layer a state still counts as on it. Default 0.4.",
                    [](ToolConfig& c) -> double& { return c.map.volume_thickness_m; }, Check::Positive, true));
    f.push_back(num("map.surface_reach_m", "m",
                    "Lateral reach of a surfel when asking which surfel a point is on [m]; <= 0 means d_s. Default 0.",
                    [](ToolConfig& c) -> double& { return c.map.surface_reach_m; }, Check::Finite, true));
    f.push_back(integer("map.num_threads", "Build threads; 0 means all cores. The map does not depend on it. Default 0.",
                        [](ToolConfig& c) -> int& { return c.map.num_threads; }, 0, true));
    f.push_back(bytes("map.memory_limit_bytes",
                      "Refuse, before allocating, a build estimated to need more than this [bytes]; 0 means no limit. "
                      "Default 0.",
                      [](ToolConfig& c) -> std::size_t& { return c.map.memory_limit_bytes; }, true));
    f.push_back(flag("map.preprocess.remove_non_finite",
                     "Drop points with a NaN or Inf coordinate. Always true (a map cannot use them); false is refused.",
                     [](ToolConfig& c) -> bool& { return c.map.preprocess.remove_non_finite; }, true));
    f.push_back(num("map.preprocess.voxel_leaf_m", "m",
                    "Voxel down-sampling leaf [m] (keeps each voxel's centroid); 0 disables it. Speeds up very dense "
                    "clouds. Default 0.",
                    [](ToolConfig& c) -> double& { return c.map.preprocess.voxel_leaf_m; }, Check::NonNegative, true));
    f.push_back(integer("map.preprocess.sor_k",
                        "Statistical outlier removal: neighbours per point; 0 disables it. Default 0.",
                        [](ToolConfig& c) -> int& { return c.map.preprocess.sor_k; }, 0, true));
    f.push_back(num("map.preprocess.sor_stddev", "",
                    "Statistical outlier removal: drop points whose mean neighbour distance is more than this many "
                    "standard deviations above the cloud's mean. Default 2.",
                    [](ToolConfig& c) -> double& { return c.map.preprocess.sor_stddev; }, Check::Positive, true));
    // ---- robot
    f.push_back(choice(
        "robot.motion_model",
        "se2 (differential or omnidirectional drive: straight lines, turns on the spot), dubins (car, forward "
        "only) or reeds_shepp (car with reverse). Default se2. --model overrides it.",
        [](ToolConfig& c) { return toString(c.robot.motion_model); },
        [](ToolConfig& c, const std::string& s) { c.robot.motion_model = parseMotionModel(s); }, false));
    f.push_back(num("robot.turning_radius_m", "m", "Minimum turning radius for dubins and reeds_shepp [m]. Default 2.",
                    [](ToolConfig& c) -> double& { return c.robot.turning_radius_m; }, Check::Positive, false));
    f.push_back(num("robot.length_m", "m", "Footprint along the heading [m] (body check). Default 1.",
                    [](ToolConfig& c) -> double& { return c.robot.length_m; }, Check::Positive, false));
    f.push_back(num("robot.width_m", "m", "Footprint across the heading [m] (body check). Default 0.6.",
                    [](ToolConfig& c) -> double& { return c.robot.width_m; }, Check::Positive, false));
    f.push_back(num("robot.height_m", "m",
                    "Top of the body above the ground [m]: a surface with material directly above it closer than this is a "
                    "ceiling (no headroom); the body check also uses it. Default 1.",
                    [](ToolConfig& c) -> double& { return c.robot.height_m; }, Check::Positive, false));
    f.push_back(num("robot.elevation_m", "m",
                    "d_e [m]: height of the robot's reference point (its state, the path's z) above the ground along "
                    "the normal (eq. 7); the map's surfel layer is built at this height. A map loaded with --map "
                    "must have been built with the same value. Default 0.2.",
                    [](ToolConfig& c) -> double& { return c.robot.elevation_m; }, Check::NonNegative, true));
    f.push_back(num("robot.max_step_m", "m",
                    "Highest step a motion may climb or drop between two checked states [m]; also keeps paths from "
                    "jumping between layers (road and deck). Default 0.15.",
                    [](ToolConfig& c) -> double& { return c.robot.max_step_m; }, Check::Positive, false));
    f.push_back(Field{
        "robot.motion_resolution_m",
        "Distance between states checked along a motion [m], in (0, 0.25]; also the spacing of path.csv rows. Default 0.05.",
        false, [](ToolConfig& c) { return formatDouble(c.robot.motion_resolution_m); },
        [](ToolConfig& c) { return Json(c.robot.motion_resolution_m); },
        [](ToolConfig& c, const std::string& s) {
          const double v = readDouble(s, Check::Positive, "m");
          if (v > 0.25) throw BadValue{"must be in (0, 0.25] (path.csv rows are at most 0.25 m apart), got " + s};
          c.robot.motion_resolution_m = v;
        }});
    f.push_back(flag("robot.check_body",
                     "Check that the body box (length x width, from the ground clearance up to height_m) holds no cloud "
                     "point at every checked state: needed for low ceilings. Default false.",
                     [](ToolConfig& c) -> bool& { return c.robot.check_body; }, false));
    struct RangeSpec {
      const char* name;
      const char* unit;
      CriticRange& (*ref)(ToolConfig&);
    };
    const RangeSpec ranges[] = {
        {"tilt_deg", "deg", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.tilt_deg; }},
        {"roughness_m", "m", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.roughness_m; }},
        {"height_diff_m", "m", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.height_diff_m; }},
        {"clearance_m", "m", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.clearance_m; }},
    };
    for (const RangeSpec& r : ranges) {
      const std::string base = std::string("robot.critics.") + r.name;
      for (const bool is_max : {false, true}) {
        const auto ref = r.ref;
        const std::string unit = r.unit;
        f.push_back(Field{base + (is_max ? ".max" : ".min"), "", true,
                          [ref, is_max](ToolConfig& c) { return formatDouble(is_max ? ref(c).max : ref(c).min); },
                          [ref, is_max](ToolConfig& c) { return Json(is_max ? ref(c).max : ref(c).min); },
                          [ref, is_max, unit](ToolConfig& c, const std::string& s) {
                            (is_max ? ref(c).max : ref(c).min) = readDouble(s, Check::NonNegative, unit);
                          }});
      }
    }
    const char* weight_doc =
        "Weights of the critics in the cost (eq. 6), >= 0; only their ratios matter. Default 0.25 each.";
    f.push_back(num("robot.critics.w_tilt", "", std::string("w_t: the weight of the tilt. ") + weight_doc,
                    [](ToolConfig& c) -> double& { return c.robot.critics.w_tilt; }, Check::NonNegative, true));
    f.push_back(num("robot.critics.w_roughness", "", "w_pd: weight of the roughness.",
                    [](ToolConfig& c) -> double& { return c.robot.critics.w_roughness; }, Check::NonNegative, true));
    f.push_back(num("robot.critics.w_height_diff", "", "w_hd: weight of the height difference.",
                    [](ToolConfig& c) -> double& { return c.robot.critics.w_height_diff; }, Check::NonNegative, true));
    f.push_back(num("robot.critics.w_clearance", "", "w_gc: weight of the ground clearance critic.",
                    [](ToolConfig& c) -> double& { return c.robot.critics.w_clearance; }, Check::NonNegative, true));
    f.push_back(num("robot.critics.max_cost", "",
                    "M: costs range over [0, M]; non-traversable surfels cost M. Default 255 (the paper's RGB encoding).",
                    [](ToolConfig& c) -> double& { return c.robot.critics.max_cost; }, Check::Positive, true));
    // ---- planner
    f.push_back(choice(
        "planner.planner",
        "OMPL geometric planner (case-insensitive): RRTConnect, PRM, PRMstar, LazyPRM, LazyPRMstar, RRT, RRTstar, "
        "InformedRRTstar, BITstar, FMT, KPIECE1, BKPIECE1, LBKPIECE1, SBL, EST, ProjEST, SST, TRRT, "
        "AnytimePathShortening. Default RRTConnect: stops at its first solution, then the path is shortcut and "
        "smoothed; the optimizing planners (PRMstar, RRTstar, BITstar, ...) use the whole time_s. --planner overrides it.",
        [](ToolConfig& c) { return c.planner.planner; },
        [](ToolConfig& c, const std::string& s) { c.planner.planner = canonicalPlanner(s); }, false));
    f.push_back(choice(
        "planner.objective",
        "What the optimizing planners and the path simplification minimise: length (3-D path length), cost "
        "(SCOO, the surfel cost integrated along the path, cost x m) or combined (length + cost_weight x "
        "cost). Default length. --objective overrides it.",
        [](ToolConfig& c) { return toString(c.planner.objective); },
        [](ToolConfig& c, const std::string& s) { c.planner.objective = parseObjective(s); }, false));
    f.push_back(num("planner.cost_weight", "",
                    "Weight of the surfel cost in the combined objective [m per cost x m]. Default 4/255: crossing 1 m "
                    "of ground of cost M counts like a 4 m detour.",
                    [](ToolConfig& c) -> double& { return c.planner.cost_weight; }, Check::NonNegative, false));
    f.push_back(num("planner.time_s", "s",
                    "Planning time budget [s], > 0. Default 5: RRTConnect solves 100 m scenes well within it. --time "
                    "overrides it.",
                    [](ToolConfig& c) -> double& { return c.planner.time_s; }, Check::Positive, false));
    f.push_back(flag("planner.surfel_sampling",
                     "Sample states on traversable surfels (the paper's surfel sampler); false: OMPL's uniform "
                     "sampling, for comparisons only. Default true.",
                     [](ToolConfig& c) -> bool& { return c.planner.surfel_sampling; }, false));
    f.push_back(flag("planner.cost_weighted_sampling", "Sample cheap surfels more often. Default false.",
                     [](ToolConfig& c) -> bool& { return c.planner.cost_weighted_sampling; }, false));
    f.push_back(flag("planner.restrict_to_start_region",
                     "Sample only the traversable region connected to the start. Default false.",
                     [](ToolConfig& c) -> bool& { return c.planner.restrict_to_start_region; }, false));
    f.push_back(num("planner.snap_tolerance_m", "m",
                    "Start and goal must lie within this of traversable ground; they are moved onto it [m]. Default 1.",
                    [](ToolConfig& c) -> double& { return c.planner.snap_tolerance_m; }, Check::Positive, false));
    f.push_back(num("planner.goal_tolerance_m", "m",
                    "A solution is exact when its end is within this of the goal [m]. Default 0.2 (the paper's).",
                    [](ToolConfig& c) -> double& { return c.planner.goal_tolerance_m; }, Check::Positive, false));
    f.push_back(flag("planner.simplify", "Shortcut and smooth exact solutions (they stay valid). Default true.",
                     [](ToolConfig& c) -> bool& { return c.planner.simplify; }, false));
    return f;
  }();
  return table;
}

const Field* findField(const std::string& key) {
  for (const Field& f : fields())
    if (f.key == key) return &f;
  return nullptr;
}

bool isSection(const std::string& key) {
  for (const Field& f : fields())
    if (f.key.size() > key.size() && f.key.compare(0, key.size(), key) == 0 && f.key[key.size()] == '.') return true;
  return false;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& key) {
  std::string best;
  std::size_t best_d = 4;  // only close misspellings
  std::vector<std::string> candidates;
  for (const Field& f : fields()) {
    candidates.push_back(f.key);
    for (std::size_t p = f.key.find('.'); p != std::string::npos; p = f.key.find('.', p + 1))
      candidates.push_back(f.key.substr(0, p));
  }
  for (const std::string& c : candidates) {
    const std::size_t d = editDistance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // The right name in the wrong section, e.g. map.tilt_deg.max for robot.critics.tilt_deg.max.
  if (best.empty()) {
    const std::string leaf = key.substr(key.find('.') == std::string::npos ? 0 : key.find('.') + 1);
    for (const std::string& c : candidates)
      if (c.size() > leaf.size() && c.compare(c.size() - leaf.size(), leaf.size(), leaf) == 0 &&
          c[c.size() - leaf.size() - 1] == '.') {
        best = c;
        break;
      }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

void readNode(const YAML::Node& node, const std::string& prefix, ToolConfig& cfg, const std::string& file,
              std::set<std::string>& seen) {
  for (const auto& kv : node) {
    const YAML::Node name = kv.first;
    const YAML::Node value = kv.second;
    const int line = name.Mark().line + 1;
    const std::string where = file + ":" + std::to_string(line) + ": ";
    if (!name.IsScalar()) throw UsageError(where + "keys must be plain names");
    const std::string key = prefix.empty() ? name.Scalar() : prefix + "." + name.Scalar();
    if (seen.count(key)) throw UsageError(where + "key '" + key + "' is given twice");
    seen.insert(key);
    const Field* field = findField(key);
    if (!field && !isSection(key)) throw UsageError(where + "unknown key '" + key + "'" + suggestion(key));
    if (value.IsMap()) {
      if (field) throw UsageError(where + key + ": expected a single value, got a mapping");
      readNode(value, key, cfg, file, seen);
    } else if (value.IsSequence()) {
      throw UsageError(where + key + ": expected " + (field ? "a single value" : "a mapping of keys") + ", got a list");
    } else if (value.IsNull() || !value.IsDefined()) {
      if (field) throw UsageError(where + key + ": no value given");
      // an empty section ("robot:" alone) keeps its defaults
    } else {
      if (!field) throw UsageError(where + "'" + key + "' is a section: expected a mapping of keys, got '" + value.Scalar() + "'");
      try {
        field->set(cfg, value.Scalar());
      } catch (const BadValue& e) {
        throw UsageError(where + key + ": " + e.what);
      }
    }
  }
}

void wrapComment(std::ostringstream& out, const std::string& text, const std::string& indent) {
  const std::size_t width = 100;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && indent.size() + 2 + line.size() + 1 + word.size() > width) {
      out << indent << "# " << line << "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out << indent << "# " << line << "\n";
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t b = 0;
  for (std::size_t p = key.find('.'); p != std::string::npos; p = key.find('.', b)) {
    parts.push_back(key.substr(b, p - b));
    b = p + 1;
  }
  parts.push_back(key.substr(b));
  return parts;
}

void putJson(Json& root, const std::string& key, Json value) {
  Json* node = &root;
  const std::vector<std::string> parts = split(key);
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) node = &(*node)[parts[k]];
  (*node)[parts.back()] = std::move(value);
}

}  // namespace

std::string canonicalPlanner(const std::string& name) {
  try {
    return canonicalPlannerName(name);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  }
}

ToolConfig loadConfig(const std::string& path) {
  YAML::Node root;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw UsageError("cannot read config file '" + path + "': it is a directory");
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw UsageError("cannot read config file '" + path + "' (missing or unreadable)");
  } catch (const YAML::ParserException& e) {
    throw UsageError(path + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw UsageError(path + ": invalid YAML: " + e.msg);
  }
  ToolConfig cfg;
  if (root.IsNull() || !root.IsDefined()) return cfg;  // an empty file: all defaults
  if (!root.IsMap())
    throw UsageError(path + ": expected a mapping with the sections map, robot and planner (see --print-config)");
  std::set<std::string> seen;
  readNode(root, "", cfg, path, seen);
  if (!cfg.map.preprocess.remove_non_finite)
    throw UsageError(path + ": map.preprocess.remove_non_finite: must be true (a map cannot use NaN or Inf points)");
  const std::pair<const char*, const CriticRange*> ranges[] = {{"tilt_deg", &cfg.robot.critics.tilt_deg},
                                                               {"roughness_m", &cfg.robot.critics.roughness_m},
                                                               {"height_diff_m", &cfg.robot.critics.height_diff_m},
                                                               {"clearance_m", &cfg.robot.critics.clearance_m}};
  for (const auto& [name, r] : ranges)
    if (r->min > r->max)
      throw UsageError(path + ": robot.critics." + name + ": min " + formatDouble(r->min) + " > max " + formatDouble(r->max));
  try {
    cfg.mapParams().validate();
    cfg.robot.validate();
  } catch (const surfel_nav::Error& e) {
    throw UsageError(path + ": " + e.what());
  }
  return cfg;
}

std::string defaultConfigYaml() {
  ToolConfig cfg;
  std::ostringstream out;
  out << "# surfel_nav " << SURFEL_NAV_VERSION_STRING << " configuration: every parameter with its unit and default.\n"
      << "# Start from `surfel_nav_plan --print-config > robot.yaml`, edit, and pass it with --config robot.yaml to\n"
      << "# surfel_nav_map and surfel_nav_plan. Keys left out keep their defaults; unknown keys and bad values are\n"
      << "# errors naming the key.\n";
  std::vector<std::string> prev;
  for (const Field& f : fields()) {
    const std::vector<std::string> parts = split(f.key);
    std::size_t common = 0;
    while (common < prev.size() && common + 1 < parts.size() && prev[common] == parts[common]) ++common;
    for (std::size_t d = common; d + 1 < parts.size(); ++d) {
      std::string section;
      for (std::size_t k = 0; k <= d; ++k) section += (k ? "." : "") + parts[k];
      const std::string indent(2 * d, ' ');
      if (d == 0) out << "\n";
      for (const auto& [name, doc] : sectionDocs())
        if (name == section) wrapComment(out, doc, indent);
      out << indent << parts[d] << ":\n";
    }
    const std::string indent(2 * (parts.size() - 1), ' ');
    if (!f.doc.empty()) wrapComment(out, f.doc, indent);
    out << indent << parts.back() << ": " << f.text(cfg) << "\n";
    prev.assign(parts.begin(), parts.end() - 1);
  }
  return out.str();
}

nlohmann::ordered_json configJson(const ToolConfig& cfg_in, bool map_only) {
  ToolConfig cfg = cfg_in;
  Json root = Json::object();
  for (const Field& f : fields())
    if (!map_only || f.map_build) putJson(root, f.key, f.json(cfg));
  return root;
}

nlohmann::ordered_json mapParamsJson(const SurfelMapParams& params) {
  ToolConfig cfg;
  cfg.map = params;
  cfg.robot.critics = params.critics;
  cfg.robot.elevation_m = params.elevation_m;
  cfg.robot.height_m = params.min_headroom_m;
  return configJson(cfg, true);
}

}  // namespace surfel_nav::tools
