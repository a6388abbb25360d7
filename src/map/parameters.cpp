// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/map/parameters.hpp"

#include <cmath>
#include <sstream>

#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/surfel_map_params.hpp"

namespace surfel_nav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Builders of table rows, one per kind of value.
ParameterInfo real(std::string key, std::string symbol, std::string unit, double min, bool min_open,
                   std::string meaning, double max = kInf, bool max_open = false) {
  ParameterInfo p;
  p.key = std::move(key);
  p.symbol = std::move(symbol);
  p.unit = std::move(unit);
  p.kind = ParameterKind::Real;
  p.min = min;
  p.min_open = min_open;
  p.max = max;
  p.max_open = max_open;
  p.length = p.unit == "m";
  p.meaning = std::move(meaning);
  return p;
}
ParameterInfo positive(std::string key, std::string symbol, std::string unit, std::string meaning) {
  return real(std::move(key), std::move(symbol), std::move(unit), 0.0, true, std::move(meaning));
}
ParameterInfo nonNegative(std::string key, std::string symbol, std::string unit, std::string meaning) {
  return real(std::move(key), std::move(symbol), std::move(unit), 0.0, false, std::move(meaning));
}
ParameterInfo anyReal(std::string key, std::string unit, std::string meaning) {
  return real(std::move(key), "", std::move(unit), -kInf, false, std::move(meaning));
}
ParameterInfo integer(std::string key, std::string unit, double min, std::string meaning) {
  ParameterInfo p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.kind = ParameterKind::Integer;
  p.min = min;
  p.meaning = std::move(meaning);
  return p;
}
ParameterInfo flag(std::string key, std::string meaning) {
  ParameterInfo p;
  p.key = std::move(key);
  p.kind = ParameterKind::Flag;
  p.meaning = std::move(meaning);
  return p;
}
ParameterInfo choice(std::string key, std::string choices, std::string meaning) {
  ParameterInfo p;
  p.key = std::move(key);
  p.kind = ParameterKind::Choice;
  p.choices = std::move(choices);
  p.meaning = std::move(meaning);
  return p;
}
ParameterInfo range(std::string key, std::string symbol, std::string unit, std::string meaning) {
  ParameterInfo p;
  p.key = std::move(key);
  p.symbol = std::move(symbol);
  p.unit = std::move(unit);
  p.kind = ParameterKind::Range;
  p.min = 0.0;
  p.meaning = std::move(meaning);
  return p;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string ParameterInfo::name() const {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string ParameterInfo::accepted() const {
  switch (kind) {
    case ParameterKind::Flag: return "true or false";
    case ParameterKind::Choice: {
      const std::size_t last = choices.rfind(", ");
      return last == std::string::npos ? choices : choices.substr(0, last) + " or " + choices.substr(last + 2);
    }
    case ParameterKind::Range:
      return "a range with " + std::string(min_open ? "> " : ">= ") + number(min) + " <= min <= max";
    case ParameterKind::Real:
    case ParameterKind::Integer: break;
  }
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    return "in " + std::string(min_open ? "(" : "[") + number(min) + ", " + number(max) + (max_open ? ")" : "]");
  if (has_min) return std::string(min_open ? "> " : ">= ") + number(min);
  if (has_max) return std::string(max_open ? "< " : "<= ") + number(max);
  return kind == ParameterKind::Integer ? "any integer" : "finite";
}

namespace {
/// Finite, an integer for Integer, within [min, max] (the extent rule apart).
bool withinBounds(const ParameterInfo& p, double v) {
  if (!std::isfinite(v)) return false;
  if (p.kind == ParameterKind::Integer && v != std::floor(v)) return false;
  if (p.min_open ? !(v > p.min) : !(v >= p.min)) return false;
  return p.max_open ? v < p.max : v <= p.max;
}
}  // namespace

bool ParameterInfo::accepts(double v) const {
  return withinBounds(*this, v) && (!length || v <= detail::kMaxLocalExtent);
}

std::string ParameterInfo::refusal(double v, const std::string& text) const {
  if (accepts(v)) return {};
  std::ostringstream m;
  m << "must be ";
  if (withinBounds(*this, v))  // only the extent rule refuses it
    m << "<= " << detail::kMaxLocalExtent << " m (the largest map extent)";
  else
    m << (kind == ParameterKind::Real && accepted() != "finite" ? "finite and " : "") << accepted();
  m << ", got ";
  if (text.empty())
    m << v;
  else
    m << text;
  return m.str();
}

void ParameterInfo::check(double v) const {
  if (accepts(v)) return;
  throw ParameterError("parameter '" + key + "'" + (symbol.empty() ? "" : " (" + symbol + ")") + " " + refusal(v));
}

const std::vector<ParameterInfo>& mapParameterTable() {
  static const std::vector<ParameterInfo> table = [] {
    std::vector<ParameterInfo> t;
    ParameterInfo ds = positive("map.sampling_voxel_m", "d_s", "m",
                                "voxel of the uniform sampling that places the surfel centres (about their spacing)");
    ds.min = SurfelMapParams::kMinSamplingVoxel;
    ds.min_open = false;
    t.push_back(ds);
    t.push_back(positive("map.neighbor_radius_m", "r_s", "m",
                         "radius whose cloud points fit a surfel's plane and give its critics (the default, 3 d_s, is "
                         "the published configuration)"));
    t.push_back(anyReal("map.disc_radius_m", "m", "surfel disc radius; ≤ 0 means d_s / 2 (the paper's choice)"));
    t.push_back(integer("map.min_neighbors", "points", 3,
                        "fewer points within r_s and the surfel is non-traversable (\"too few points\")"));
    t.push_back(choice("map.plane_fit", "ransac, pca",
                       "`ransac` (the paper's, scored by MSAC's cost, refined by least squares) or `pca`"));
    t.push_back(positive("map.layer_gap_m", "", "m",
                         "empty vertical gap that separates two surfaces over the same x, y (a slab's faces, a deck "
                         "and the road below); material above a surface across it is a ceiling"));
    t.push_back(choice("map.height_diff", "plane_step, z_range",
                       "what `hd_s` measures: `plane_step` (the step across the fitted plane, the same at any r_s and "
                       "slope) or `z_range` (eq. 4, max z - min z, which grows with r_s on a slope)"));
    t.push_back(positive("map.ransac_threshold_m", "", "m",
                         "RANSAC inlier distance; a quantised cloud whose height step q has 0.75 q above it is fitted "
                         "by least squares"));
    t.push_back(integer("map.ransac_max_iterations", "", 1,
                        "RANSAC iterations at most (it stops earlier once `ransac_confidence` is reached)"));
    t.push_back(real("map.ransac_confidence", "", "", 0.0, true, "RANSAC stops once this confident", 1.0, true));
    t.push_back(
        positive("map.waffle_step_m", "s_size", "m", "step of the stacked discs of the \"waffle\" occupancy volume"));
    t.push_back(positive("map.volume_thickness_m", "", "m",
                         "thickness of a surfel's occupancy volume along its normal: how far off the surface layer a "
                         "state still counts as on it"));
    t.push_back(anyReal("map.surface_reach_m", "m",
                        "lateral reach of a surfel when asking which surfel a point is on; ≤ 0 means d_s"));
    t.push_back(integer("map.num_threads", "", 0, "build threads, 0 = all cores (the map does not depend on it)"));
    t.push_back(integer("map.memory_limit_bytes", "bytes", 0,
                        "refuse, before allocating, a build estimated to need more; 0 = no limit"));
    t.push_back(nonNegative("map.min_headroom_m", "", "m",
                            "free height a surfel needs above it, 0 = no ceiling test (the tools set it to "
                            "`robot.height_m`)"));
    t.push_back(flag("map.preprocess.remove_non_finite", "drop NaN / Inf points; always on (false is refused)"));
    t.push_back(nonNegative("map.preprocess.voxel_leaf_m", "", "m",
                            "voxel down-sampling before the build (0 = off); speeds up very dense clouds"));
    t.push_back(
        integer("map.preprocess.sor_k", "points", 0, "statistical outlier removal: neighbours per point (0 = off)"));
    t.push_back(positive("map.preprocess.sor_stddev", "", "σ",
                         "statistical outlier removal: drop points this many standard deviations above the mean "
                         "neighbour distance"));
    return t;
  }();
  return table;
}

const std::vector<ParameterInfo>& robotParameterTable() {
  static const std::vector<ParameterInfo> table = [] {
    std::vector<ParameterInfo> t;
    t.push_back(choice("robot.motion_model", "se2, dubins, reeds_shepp",
                       "`se2` (differential or omnidirectional drive), `dubins` (car, forward only), `reeds_shepp` "
                       "(car with reverse)"));
    t.push_back(positive("robot.turning_radius_m", "", "m", "minimum turning radius (dubins, reeds_shepp)"));
    t.push_back(positive("robot.length_m", "", "m", "footprint along the heading (body check)"));
    t.push_back(positive("robot.width_m", "", "m", "footprint across the heading (body check)"));
    t.push_back(positive("robot.height_m", "", "m",
                         "top of the body above the ground: less headroom than this is a ceiling (\"no headroom\"); "
                         "also the top of the body box"));
    t.push_back(nonNegative("robot.elevation_m", "d_e", "m",
                            "height of the robot's reference point (the path's z) above the ground along the normal "
                            "(eq. 7); the map's surfel layer is built at it, and a map loaded with `--map` must have "
                            "been built with the same value"));
    t.push_back(positive("robot.max_step_m", "", "m",
                         "highest step between two checked states; also keeps paths from jumping between layers"));
    t.push_back(positive("robot.motion_resolution_m", "", "m",
                         "distance between checked states along a motion (a seam between surfels no wider is "
                         "crossed); the spacing of `path.csv`, at most 0.25 in the tools"));
    t.push_back(flag("robot.check_body",
                     "check that the body box (footprint × from the ground clearance to `height_m`) holds no cloud "
                     "point"));
    t.push_back(range("robot.critics.tilt_deg", "t_s", "deg",
                      "the ground's slope: the larger of the plane's roll and pitch (eq. 2). `max` is the steepest "
                      "slope the robot may climb, descend or cross"));
    t.push_back(range("robot.critics.roughness_m", "pd_s", "m",
                      "the mean distance of the points from the plane (eq. 3): gravel, grass, rubble score high, "
                      "asphalt near 0. `max` is the roughest ground the robot accepts"));
    t.push_back(range("robot.critics.height_diff_m", "hd_s", "m",
                      "the step within r_s across the fitted plane (`map.height_diff: z_range`: highest minus lowest "
                      "point, eq. 4): kerbs, steps, the edge of a drop. `max` is about the largest step the chassis "
                      "takes within one neighbourhood"));
    t.push_back(range("robot.critics.clearance_m", "gc_s", "m",
                      "how far the highest point rises above the plane (eq. 5): rocks and stumps that would hit the "
                      "underside. `max` is the robot's ground clearance (also the bottom of the body box)"));
    const char* weight = "weight in the cost (eq. 6); only the weights' ratios matter, and one must be > 0";
    t.push_back(nonNegative("robot.critics.w_tilt", "w_t", "", std::string("the tilt's ") + weight));
    t.push_back(nonNegative("robot.critics.w_roughness", "w_pd", "", std::string("the roughness's ") + weight));
    t.push_back(
        nonNegative("robot.critics.w_height_diff", "w_hd", "", std::string("the height difference's ") + weight));
    t.push_back(nonNegative("robot.critics.w_clearance", "w_gc", "", std::string("the ground clearance's ") + weight));
    t.push_back(positive("robot.critics.max_cost", "M", "",
                         "costs range over [0, M]; non-traversable surfels cost M (255: the paper's RGB encoding)"));
    return t;
  }();
  return table;
}

const ParameterInfo& parameterInfo(const std::string& key) {
  for (const auto* table : {&mapParameterTable(), &robotParameterTable()})
    for (const ParameterInfo& p : *table)
      if (p.key == key) return p;
  throw ParameterError("unknown parameter '" + key + "'");
}

}  // namespace surfel_nav
