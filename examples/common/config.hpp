// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file The tools' YAML configuration: every SurfelMapParams, RobotModel and PlannerOptions field in one
/// table (key, unit, default, meaning) that reads a file strictly, prints the documented defaults and writes
/// the values used as JSON.

#include <nlohmann/json.hpp>
#include <surfel_nav/map/surfel_map_params.hpp>
#include <surfel_nav/ompl/planning.hpp>
#include <surfel_nav/ompl/robot_model.hpp>

#include <string>

namespace surfel_nav::tools {

/// @brief Everything a tool can be configured with. The map is built with `mapParams()`: the `map` section
/// plus the robot's critic ranges, weights and elevation d_e (so map and robot never disagree).
struct ToolConfig {
  SurfelMapParams map;
  RobotModel robot;
  PlannerOptions planner;

  SurfelMapParams mapParams() const { return robot.mapParams(map); }
};

/// @brief Reads a YAML file over the defaults. Keys left out keep their defaults.
/// @throws UsageError naming the file, line and key for an unreadable file, invalid YAML, an unknown key, an
/// ill-typed or out-of-range value.
ToolConfig loadConfig(const std::string& path);

/// @brief The defaults as a commented, valid YAML file (what --print-config prints).
std::string defaultConfigYaml();

/// @brief The values of `cfg` as JSON, nested like the YAML file. `map_only`: only the keys that affect the
/// map build (map.*, robot.critics.*, robot.elevation_m).
nlohmann::ordered_json configJson(const ToolConfig& cfg, bool map_only);

/// @brief The map-build keys of a map's own parameters (e.g. one loaded from a .surfels file), as JSON.
nlohmann::ordered_json mapParamsJson(const SurfelMapParams& params);

/// Canonical OMPL planner name for `name` (as the library accepts it), or throws UsageError listing them.
std::string canonicalPlanner(const std::string& name);

}  // namespace surfel_nav::tools
