// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// A SurfelMap to and from files: the saved map, the cost-coloured surfel cloud, and a map straight from a
// cloud file. The map itself knows nothing of files (map -> io, one way).

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "surfel_nav/map/export.hpp"
#include "surfel_nav/map/surfel_map.hpp"

namespace surfel_nav {

/// @brief Reads a PCD or PLY cloud (loadCloud) and builds its map; the parameters are checked before the
/// file is read. @throws ParameterError, IoError, and everything SurfelMap::build() throws.
SURFEL_NAV_CORE_EXPORT SurfelMap buildMapFromFile(const std::string& cloud_path, const SurfelMapParams& params = {});

/// @brief Writes the map (binary, versioned, with a checksum) through a temporary file renamed into place,
/// so a failure never damages an existing file. @throws IoError.
SURFEL_NAV_CORE_EXPORT void saveMap(const SurfelMap& map, const std::string& path);

/// @brief Loads a map written by saveMap(). @throws IoError for a missing, truncated, corrupted or foreign
/// file, or one of another format version.
SURFEL_NAV_CORE_EXPORT SurfelMap loadMap(const std::string& path);

/// @brief Writes the cost-coloured surfel cloud (paper Fig. "cost values encoded with RGB"): `.pcd`
/// (PointXYZRGBNormal, binary) or `.ply` (x, y, z double, rgb, normal, cost, critics). Traversable surfels
/// go from green (cost 0) through yellow to orange (cost M); non-traversable ones are red. The costs are the
/// build-time robot's (Surfel::cost). @throws IoError.
SURFEL_NAV_CORE_EXPORT void exportCostCloud(const SurfelMap& map, const std::string& path);

/// @brief RGB of a surfel in the exported cloud.
SURFEL_NAV_CORE_EXPORT Eigen::Matrix<std::uint8_t, 3, 1> costColor(const Surfel& s, double max_cost);

}  // namespace surfel_nav
