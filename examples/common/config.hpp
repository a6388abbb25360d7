// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file The tools' YAML configuration: every SurfelMapParams, RobotModel and PlannerOptions field in one
/// table (key, unit, default, meaning) that reads a file strictly, prints the documented defaults and writes
/// the values used as JSON.

#include <nlohmann/json.hpp>
#include <surfel_nav/map/surfel_map_params.hpp>
#include <surfel_nav/ompl/planning.hpp>
#include <surfel_nav/map/robot_model.hpp>

#include <string>
#include <vector>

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

/// @brief The default of `key` (e.g. "planner.time_s") as --print-config prints it, e.g. "5".
/// @throws std::logic_error for an unknown key.
std::string configDefault(const std::string& key);

/// @brief The names of the README's parameter tables, in README order: "map", "robot", "critics" (the
/// critics' ranges), "planner".
std::vector<std::string> configMarkdownSections();

/// @brief One of the README's parameter tables (Markdown: key, unit, default, meaning), generated from the
/// configuration table with the defaults of a default-constructed ToolConfig, between the marker lines
/// `<!-- parameters:SECTION:begin -->` and `<!-- parameters:SECTION:end -->` that delimit it in README.md.
/// @throws std::invalid_argument for an unknown section.
std::string configMarkdownBlock(const std::string& section);

/// @brief All of configMarkdownSections()' blocks, separated by blank lines (what --print-config-markdown
/// prints).
std::string configMarkdownTables();

/// @brief The values of `cfg` as JSON, nested like the YAML file. `map_only`: only the keys that affect the
/// map build (map.*, robot.critics.*, robot.elevation_m).
nlohmann::ordered_json configJson(const ToolConfig& cfg, bool map_only);

/// @brief The map-build keys of a map's own parameters (e.g. one loaded from a .surfels file), as JSON.
nlohmann::ordered_json mapParamsJson(const SurfelMapParams& params);

/// Canonical OMPL planner name for `name` (as the library accepts it), or throws UsageError listing them.
std::string canonicalPlanner(const std::string& name);

}  // namespace surfel_nav::tools
