// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file Building a map from a cloud file for the tools (with phase progress), and the checks that say when
/// the parameters do not suit the cloud instead of silently producing an empty map.

#include <surfel_nav/map/surfel_map.hpp>
#include <surfel_nav/map/traversability.hpp>

#include <memory>
#include <string>
#include <vector>

namespace surfel_nav::tools {

/// Clouds above this many points get a progress display on stderr (when it is a terminal).
constexpr std::size_t kProgressPoints = 1000000;

struct BuiltMap {
  std::shared_ptr<const SurfelMap> map;
  double read_s = 0.0;   ///< reading the cloud file
  double total_s = 0.0;  ///< reading and building
};

/// @brief Reads a PCD or PLY cloud and builds its map. Shows "reading" and the build's phases on stderr for clouds of
/// more than kProgressPoints points when stderr is a terminal. @throws IoError, CloudError, ParameterError.
BuiltMap buildMapFromCloud(const std::string& cloud_path, const SurfelMapParams& params);

/// Cloud points per m^2 of surface: the median number of points within r_s of a surfel over pi r_s^2; 0 if empty.
double pointDensity(const SurfelMap& map);

/// @brief Warnings (one line each, with a hint) when the map is empty of traversable ground, when most surfels
/// have too few points for their plane, or when the robot accepts almost nothing. `trav`: judge by this robot
/// (else by the map's own critics).
std::vector<std::string> checkMap(const SurfelMap& map, const Traversability* trav = nullptr);

/// Prints each warning on stderr as "warning: ...".
void printWarnings(const char* tool, const std::vector<std::string>& warnings);

}  // namespace surfel_nav::tools
