// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "config.hpp"

#include <surfel_nav/errors.hpp>
#include <surfel_nav/map/parameters.hpp>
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
#include <stdexcept>
#include <vector>

#include "cli.hpp"

namespace surfel_nav::tools {
namespace {

using Json = nlohmann::ordered_json;

/// The tools' limit on robot.motion_resolution_m, on top of the library's (> 0): path.csv rows are at most
/// this far apart [m].
constexpr double kMaxToolMotionResolutionM = 0.25;

/// A value that does not fit its key; the reader adds file, line and key.
struct BadValue {
  std::string what;
};

std::string formatDouble(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back to the same double
  return std::string(buf, r.ptr);
}

/// The library's description of a YAML key: its entry in the map, robot or planner table
/// (surfel_nav/map/parameters.hpp); a critic's "robot.critics.tilt_deg.min" / ".max" is its range's entry.
const ParameterInfo& infoOf(const std::string& key) {
  if (key.compare(0, 8, "planner.") == 0) return plannerParameterInfo(key);
  for (const char* bound : {".min", ".max"}) {
    const std::string b = bound;
    if (key.size() > b.size() && key.compare(key.size() - b.size(), b.size(), b) == 0)
      return parameterInfo(key.substr(0, key.size() - b.size()));
  }
  return parameterInfo(key);
}

/// A number as `info` accepts it; `text` as written in the file.
double readNumber(const std::string& text, const ParameterInfo& info) {
  double v = 0.0;
  try {
    v = parseDouble(text, "");
  } catch (const UsageError&) {
    throw BadValue{"expected a number" + (info.unit.empty() ? std::string() : " [" + info.unit + "]") + ", got '" +
                   text + "'"};
  }
  if (info.kind == ParameterKind::Range) {  // one bound of a critic range
    if (!(std::isfinite(v) && v >= info.min)) throw BadValue{"must be >= " + formatDouble(info.min) + ", got " + text};
    return v;
  }
  const std::string why = info.refusal(v, text);
  if (!why.empty()) throw BadValue{why};
  return v;
}

long long readInteger(const std::string& s, const ParameterInfo& info) {
  long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw BadValue{"expected an integer, got '" + s + "'"};
  const std::string why = info.refusal(static_cast<double>(v), s);
  if (!why.empty()) throw BadValue{why};
  return v;
}

bool readBool(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  throw BadValue{"expected true or false, got '" + s + "'"};
}

/// One configuration key: where it lives in ToolConfig and how it is read, printed and written as JSON. What
/// it means, its unit and the values it accepts are the library's table's (`info`); its default is a
/// default-constructed ToolConfig's.
struct Field {
  std::string key;  ///< dotted path, e.g. "map.sampling_voxel_m"
  bool map_build;   ///< affects the map build (written to map.json)
  std::function<std::string(ToolConfig&)> text;
  std::function<Json(ToolConfig&)> json;
  std::function<void(ToolConfig&, const std::string&)> set;
  const ParameterInfo* info = nullptr;
  std::string shown_default{};  ///< the default as the README writes it ("4/255"); must equal the value exactly

  Field&& shownAs(std::string d) && {
    shown_default = std::move(d);
    return std::move(*this);
  }
};

template <class T>
using Ref = T& (*)(ToolConfig&);

Field num(std::string key, Ref<double> ref, bool map_build) {
  const ParameterInfo* info = &infoOf(key);
  return {std::move(key),
          map_build,
          [ref](ToolConfig& c) { return formatDouble(ref(c)); },
          [ref](ToolConfig& c) { return Json(ref(c)); },
          [ref, info](ToolConfig& c, const std::string& s) { ref(c) = readNumber(s, *info); },
          info};
}

Field integer(std::string key, Ref<int> ref, bool map_build) {
  const ParameterInfo* info = &infoOf(key);
  return {std::move(key),
          map_build,
          [ref](ToolConfig& c) { return std::to_string(ref(c)); },
          [ref](ToolConfig& c) { return Json(ref(c)); },
          [ref, info](ToolConfig& c, const std::string& s) {
            const long long v = readInteger(s, *info);
            if (v > 1000000000) throw BadValue{"must be <= 1000000000, got " + s};
            ref(c) = static_cast<int>(v);
          },
          info};
}

Field bytes(std::string key, Ref<std::size_t> ref, bool map_build) {
  const ParameterInfo* info = &infoOf(key);
  return {
      std::move(key),
      map_build,
      [ref](ToolConfig& c) { return std::to_string(ref(c)); },
      [ref](ToolConfig& c) { return Json(ref(c)); },
      [ref, info](ToolConfig& c, const std::string& s) { ref(c) = static_cast<std::size_t>(readInteger(s, *info)); },
      info};
}

Field flag(std::string key, Ref<bool> ref, bool map_build) {
  const ParameterInfo* info = &infoOf(key);
  return {std::move(key),
          map_build,
          [ref](ToolConfig& c) { return ref(c) ? "true" : "false"; },
          [ref](ToolConfig& c) { return Json(ref(c)); },
          [ref](ToolConfig& c, const std::string& s) { ref(c) = readBool(s); },
          info};
}

Field choice(std::string key, std::function<std::string(ToolConfig&)> get,
             std::function<void(ToolConfig&, const std::string&)> set, bool map_build) {
  const ParameterInfo* info = &infoOf(key);
  return {std::move(key),
          map_build,
          get,
          [get](ToolConfig& c) { return Json(get(c)); },
          [set](ToolConfig& c, const std::string& s) {
            try {
              set(c, s);
            } catch (const std::exception& e) {
              throw BadValue{e.what()};
            }
          },
          info};
}

/// Comments printed above a section header (the critics' ranges: from the table).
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
      {"planner", "The OMPL planning query (surfel_nav_plan only)."},
  };
  return docs;
}

std::string toLower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// "ransac" -> PlaneFit::Ransac and the like: the names of a Choice, in the order of its enum.
template <class Enum>
Enum parseChoice(const std::string& s, const std::string& key,
                 std::initializer_list<std::pair<const char*, Enum>> names) {
  const std::string l = toLower(s);
  for (const auto& [name, value] : names)
    if (l == name) return value;
  throw std::runtime_error("expected " + infoOf(key).accepted() + ", got '" + s + "'");
}

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> f;
    // ---- map
    f.push_back(num(
        "map.sampling_voxel_m", [](ToolConfig& c) -> double& { return c.map.sampling_voxel_m; }, true));
    f.push_back(num(
        "map.neighbor_radius_m", [](ToolConfig& c) -> double& { return c.map.neighbor_radius_m; }, true));
    f.push_back(num(
        "map.disc_radius_m", [](ToolConfig& c) -> double& { return c.map.disc_radius_m; }, true));
    f.push_back(integer(
        "map.min_neighbors", [](ToolConfig& c) -> int& { return c.map.min_neighbors; }, true));
    f.push_back(choice(
        "map.plane_fit", [](ToolConfig& c) { return std::string(c.map.plane_fit == PlaneFit::Pca ? "pca" : "ransac"); },
        [](ToolConfig& c, const std::string& s) {
          c.map.plane_fit =
              parseChoice<PlaneFit>(s, "map.plane_fit", {{"ransac", PlaneFit::Ransac}, {"pca", PlaneFit::Pca}});
        },
        true));
    f.push_back(num(
        "map.layer_gap_m", [](ToolConfig& c) -> double& { return c.map.layer_gap_m; }, true));
    f.push_back(choice(
        "map.height_diff",
        [](ToolConfig& c) { return std::string(c.map.height_diff == HeightDiff::ZRange ? "z_range" : "plane_step"); },
        [](ToolConfig& c, const std::string& s) {
          c.map.height_diff = parseChoice<HeightDiff>(
              s, "map.height_diff", {{"plane_step", HeightDiff::PlaneStep}, {"z_range", HeightDiff::ZRange}});
        },
        true));
    f.push_back(num(
        "map.ransac_threshold_m", [](ToolConfig& c) -> double& { return c.map.ransac_threshold_m; }, true));
    f.push_back(integer(
        "map.ransac_max_iterations", [](ToolConfig& c) -> int& { return c.map.ransac_max_iterations; }, true));
    f.push_back(num(
        "map.ransac_confidence", [](ToolConfig& c) -> double& { return c.map.ransac_confidence; }, true));
    f.push_back(num(
        "map.waffle_step_m", [](ToolConfig& c) -> double& { return c.map.waffle_step_m; }, true));
    f.push_back(num(
        "map.volume_thickness_m", [](ToolConfig& c) -> double& { return c.map.volume_thickness_m; }, true));
    f.push_back(num(
        "map.surface_reach_m", [](ToolConfig& c) -> double& { return c.map.surface_reach_m; }, true));
    f.push_back(integer(
        "map.num_threads", [](ToolConfig& c) -> int& { return c.map.num_threads; }, true));
    f.push_back(bytes(
        "map.memory_limit_bytes", [](ToolConfig& c) -> std::size_t& { return c.map.memory_limit_bytes; }, true));
    f.push_back(flag(
        "map.preprocess.remove_non_finite", [](ToolConfig& c) -> bool& { return c.map.preprocess.remove_non_finite; },
        true));
    f.push_back(num(
        "map.preprocess.voxel_leaf_m", [](ToolConfig& c) -> double& { return c.map.preprocess.voxel_leaf_m; }, true));
    f.push_back(integer(
        "map.preprocess.sor_k", [](ToolConfig& c) -> int& { return c.map.preprocess.sor_k; }, true));
    f.push_back(num(
        "map.preprocess.sor_stddev", [](ToolConfig& c) -> double& { return c.map.preprocess.sor_stddev; }, true));
    // ---- robot
    f.push_back(choice(
        "robot.motion_model", [](ToolConfig& c) { return toString(c.robot.motion_model); },
        [](ToolConfig& c, const std::string& s) { c.robot.motion_model = parseMotionModel(s); }, false));
    f.push_back(num(
        "robot.turning_radius_m", [](ToolConfig& c) -> double& { return c.robot.turning_radius_m; }, false));
    f.push_back(num(
        "robot.length_m", [](ToolConfig& c) -> double& { return c.robot.length_m; }, false));
    f.push_back(num(
        "robot.width_m", [](ToolConfig& c) -> double& { return c.robot.width_m; }, false));
    f.push_back(num(
        "robot.height_m", [](ToolConfig& c) -> double& { return c.robot.height_m; }, false));
    f.push_back(num(
        "robot.elevation_m", [](ToolConfig& c) -> double& { return c.robot.elevation_m; }, true));
    f.push_back(num(
        "robot.max_step_m", [](ToolConfig& c) -> double& { return c.robot.max_step_m; }, false));
    Field resolution = num(
        "robot.motion_resolution_m", [](ToolConfig& c) -> double& { return c.robot.motion_resolution_m; }, false);
    resolution.set = [info = resolution.info](ToolConfig& c, const std::string& s) {
      const double v = readNumber(s, *info);
      // The tools' own rule, on top of the library's: path.csv rows are at most 0.25 m apart.
      if (v > kMaxToolMotionResolutionM)
        throw BadValue{"must be in (0, 0.25] (path.csv rows are at most 0.25 m apart), got " + s};
      c.robot.motion_resolution_m = v;
    };
    f.push_back(std::move(resolution));
    f.push_back(flag(
        "robot.check_body", [](ToolConfig& c) -> bool& { return c.robot.check_body; }, false));
    using RangeRef = CriticRange& (*)(ToolConfig&);
    const std::pair<const char*, RangeRef> ranges[] = {
        {"tilt_deg", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.tilt_deg; }},
        {"roughness_m", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.roughness_m; }},
        {"height_diff_m", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.height_diff_m; }},
        {"clearance_m", [](ToolConfig& c) -> CriticRange& { return c.robot.critics.clearance_m; }},
    };
    for (const auto& [name, ref] : ranges) {
      const std::string base = std::string("robot.critics.") + name;
      const ParameterInfo* info = &infoOf(base);
      for (const bool is_max : {false, true}) {
        const RangeRef r = ref;
        f.push_back(Field{base + (is_max ? ".max" : ".min"), true,
                          [r, is_max](ToolConfig& c) { return formatDouble(is_max ? r(c).max : r(c).min); },
                          [r, is_max](ToolConfig& c) { return Json(is_max ? r(c).max : r(c).min); },
                          [r, is_max, info](ToolConfig& c, const std::string& s) {
                            (is_max ? r(c).max : r(c).min) = readNumber(s, *info);
                          },
                          info});
      }
    }
    f.push_back(num(
        "robot.critics.w_tilt", [](ToolConfig& c) -> double& { return c.robot.critics.w_tilt; }, true));
    f.push_back(num(
        "robot.critics.w_roughness", [](ToolConfig& c) -> double& { return c.robot.critics.w_roughness; }, true));
    f.push_back(num(
        "robot.critics.w_height_diff", [](ToolConfig& c) -> double& { return c.robot.critics.w_height_diff; }, true));
    f.push_back(num(
        "robot.critics.w_clearance", [](ToolConfig& c) -> double& { return c.robot.critics.w_clearance; }, true));
    f.push_back(num(
        "robot.critics.max_cost", [](ToolConfig& c) -> double& { return c.robot.critics.max_cost; }, true));
    // ---- planner
    f.push_back(choice(
        "planner.planner", [](ToolConfig& c) { return c.planner.planner; },
        [](ToolConfig& c, const std::string& s) { c.planner.planner = canonicalPlanner(s); }, false));
    f.push_back(choice(
        "planner.objective", [](ToolConfig& c) { return toString(c.planner.objective); },
        [](ToolConfig& c, const std::string& s) { c.planner.objective = parseObjective(s); }, false));
    f.push_back(num(
                    "planner.cost_weight", [](ToolConfig& c) -> double& { return c.planner.cost_weight; }, false)
                    .shownAs("4/255"));
    f.push_back(num(
        "planner.time_s", [](ToolConfig& c) -> double& { return c.planner.time_s; }, false));
    f.push_back(flag(
        "planner.surfel_sampling", [](ToolConfig& c) -> bool& { return c.planner.surfel_sampling; }, false));
    f.push_back(flag(
        "planner.cost_weighted_sampling", [](ToolConfig& c) -> bool& { return c.planner.cost_weighted_sampling; },
        false));
    f.push_back(flag(
        "planner.restrict_to_start_region", [](ToolConfig& c) -> bool& { return c.planner.restrict_to_start_region; },
        false));
    f.push_back(flag(
        "planner.refuse_unreachable", [](ToolConfig& c) -> bool& { return c.planner.refuse_unreachable; }, false));

    f.push_back(num(
        "planner.guide_sampling_fraction", [](ToolConfig& c) -> double& { return c.planner.guide_sampling_fraction; },
        false));
    f.push_back(num(
        "planner.guide_radius_m", [](ToolConfig& c) -> double& { return c.planner.guide_radius_m; }, false));
    f.push_back(num(
        "planner.guide_window_m", [](ToolConfig& c) -> double& { return c.planner.guide_window_m; }, false));
    f.push_back(num(
        "planner.range_m", [](ToolConfig& c) -> double& { return c.planner.range_m; }, false));
    f.push_back(num(
        "planner.snap_tolerance_m", [](ToolConfig& c) -> double& { return c.planner.snap_tolerance_m; }, false));
    f.push_back(num(
        "planner.goal_tolerance_m", [](ToolConfig& c) -> double& { return c.planner.goal_tolerance_m; }, false));
    f.push_back(num(
        "planner.goal_heading_tolerance_deg",
        [](ToolConfig& c) -> double& { return c.planner.goal_heading_tolerance_deg; }, false));
    f.push_back(flag(
        "planner.simplify", [](ToolConfig& c) -> bool& { return c.planner.simplify; }, false));
    return f;
  }();
  return table;
}

/// "d_s [m]" / "[m]" / "": the symbol and unit that open a key's comment.
std::string symbolAndUnit(const ParameterInfo& info) {
  std::string s = info.symbol;
  if (!info.unit.empty()) s += (s.empty() ? "[" : " [") + info.unit + "]";
  return s;
}

/// The comment above a key in --print-config: symbol [unit]: meaning; accepted values; the default.
std::string yamlDoc(const ParameterInfo& info, const std::string& default_text) {
  std::string meaning = info.meaning;
  const std::string head = symbolAndUnit(info);
  // A sentence of its own starts with a capital, unless it starts with a name (`ransac`).
  if (head.empty() && !meaning.empty() && meaning[0] != '`')
    meaning[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(meaning[0])));
  meaning.erase(std::remove(meaning.begin(), meaning.end(), '`'), meaning.end());
  return (head.empty() ? "" : head + ": ") + meaning + ". " +
         (info.kind == ParameterKind::Choice || info.kind == ParameterKind::Flag
              ? ""
              : "Accepted: " + info.accepted() + ". ") +
         "Default " + default_text + ".";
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
      if (!field)
        throw UsageError(where + "'" + key + "' is a section: expected a mapping of keys, got '" + value.Scalar() +
                         "'");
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

// ---- the README's parameter tables

std::string markdownRow(const std::vector<std::string>& cells) {
  std::string row;
  for (const std::string& c : cells) {
    if (c.find('|') != std::string::npos) throw std::logic_error("configuration table: '|' in a README cell: " + c);
    row += c.empty() ? "| " : "| " + c + " ";
  }
  return row + "|\n";
}

std::string leafOf(const std::string& key) { return key.substr(key.rfind('.') + 1); }

/// The default of `f` (a default-constructed ToolConfig's value) as the README shows it.
std::string shownDefault(const Field& f) {
  ToolConfig cfg;
  const std::string value = f.text(cfg);
  if (f.shown_default.empty()) return value;
  // A fraction n/d, which must be exactly the value.
  const std::size_t slash = f.shown_default.find('/');
  bool same = false;
  if (slash != std::string::npos) {
    try {
      same = parseDouble(f.shown_default.substr(0, slash), "") / parseDouble(f.shown_default.substr(slash + 1), "") ==
             parseDouble(value, "");
    } catch (const UsageError&) {}
  }
  if (!same)
    throw std::logic_error("configuration table: " + f.key + " is shown as '" + f.shown_default +
                           "' but its default is " + value);
  return f.shown_default;
}

/// key | unit | default | meaning, for the fields under `section` ("map", "robot", "planner"). Consecutive
/// fields with the same meaning and unit share a row; the critics' ranges (their own table) get one row.
std::string keysTable(const std::string& section) {
  std::string out = markdownRow({"key", "unit", "default", "accepted", "meaning"}) + "|---|---|---|---|---|\n";
  const std::string prefix = section + ".";
  std::vector<const Field*> group;
  const auto flush = [&] {
    if (group.empty()) return;
    std::string keys = "`" + group.front()->key.substr(prefix.size()) + "`";
    std::string defaults = shownDefault(*group.front());
    bool all_same = true;
    for (std::size_t k = 1; k < group.size(); ++k) {
      keys += ", `" + leafOf(group[k]->key) + "`";
      all_same = all_same && shownDefault(*group[k]) == shownDefault(*group.front());
    }
    if (group.size() > 1) {
      if (all_same) {
        defaults += " each";
      } else {
        for (std::size_t k = 1; k < group.size(); ++k) defaults += ", " + shownDefault(*group[k]);
      }
    }
    const ParameterInfo& info = *group.front()->info;
    out += markdownRow(
        {keys, info.unit, defaults, info.accepted(), (info.symbol.empty() ? "" : info.symbol + ": ") + info.meaning});
    group.clear();
  };
  bool ranges_listed = false;
  for (const Field& f : fields()) {
    if (f.key.compare(0, prefix.size(), prefix) != 0) continue;
    if (f.info->meaning.empty()) throw std::logic_error("configuration table: " + f.key + " has no meaning");
    if (f.info->kind == ParameterKind::Range) {  // a critic's min or max: listed in the critics' table
      flush();
      if (!ranges_listed) {
        const std::string sub = f.key.substr(prefix.size(), f.key.find('.', prefix.size()) - prefix.size());
        out += markdownRow({"`" + sub + ".*`", "", "", "", "the four critics, below"});
      }
      ranges_listed = true;
      continue;
    }
    if (!group.empty() && group.front()->info->meaning != f.info->meaning) flush();
    group.push_back(&f);
  }
  flush();
  return out;
}

/// key | paper | default range | meaning, for the critics' ranges (robot.critics.*.min / max).
std::string criticsTable() {
  std::string out =
      markdownRow({"key", "paper", "default range", "what it measures, and what its `max` means for the robot"}) +
      "|---|---|---|---|\n";
  const std::vector<Field>& all = fields();
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Field& lo = all[k];
    if (lo.info->kind != ParameterKind::Range) continue;
    const Field& hi = all.at(k + 1);
    if (leafOf(lo.key) != "min" || leafOf(hi.key) != "max")
      throw std::logic_error("configuration table: " + lo.key + " is not followed by its max");
    const std::string robot = "robot.", min = ".min";
    const std::string name = lo.key.substr(robot.size(), lo.key.size() - robot.size() - min.size());
    out += markdownRow({"`" + name + "`", lo.info->symbol,
                        "[" + shownDefault(lo) + ", " + shownDefault(hi) + "] " + lo.info->unit, lo.info->meaning});
    ++k;
  }
  return out;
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
  if (std::filesystem::is_directory(path, ec))
    throw UsageError("cannot read config file '" + path + "': it is a directory");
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
      throw UsageError(path + ": robot.critics." + name + ": min " + formatDouble(r->min) + " > max " +
                       formatDouble(r->max));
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
      if (d + 2 == parts.size() && f.info->kind == ParameterKind::Range) {  // a critic's range, from the table
        const Field* lo = findField(section + ".min");
        const Field* hi = findField(section + ".max");
        wrapComment(out, yamlDoc(*f.info, "[" + lo->text(cfg) + ", " + hi->text(cfg) + "]"), indent);
      }
      out << indent << parts[d] << ":\n";
    }
    const std::string indent(2 * (parts.size() - 1), ' ');
    if (f.info->kind != ParameterKind::Range) wrapComment(out, yamlDoc(*f.info, f.text(cfg)), indent);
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

namespace surfel_nav::tools {

std::string configDefault(const std::string& key) {
  const Field* f = findField(key);
  if (!f) throw std::logic_error("no configuration key '" + key + "'");
  ToolConfig cfg;
  return f->text(cfg);
}

std::vector<std::string> configMarkdownSections() { return {"map", "robot", "critics", "planner"}; }

std::string configMarkdownBlock(const std::string& section) {
  std::string table;
  if (section == "critics")
    table = criticsTable();
  else if (section == "map" || section == "robot" || section == "planner")
    table = keysTable(section);
  else
    throw std::invalid_argument("no parameter table '" + section + "'");
  return "<!-- parameters:" + section + ":begin -->\n\n" + table + "\n<!-- parameters:" + section + ":end -->\n";
}

std::string configMarkdownTables() {
  std::string out;
  for (const std::string& section : configMarkdownSections())
    out += (out.empty() ? "" : "\n") + configMarkdownBlock(section);
  return out;
}

}  // namespace surfel_nav::tools
