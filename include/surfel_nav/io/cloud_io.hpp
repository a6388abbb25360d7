// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief Reads the x, y, z fields (float or double) of a PCD (any PCL encoding) or PLY file, chosen by
/// extension. Non-finite points are kept (the map build drops them).
/// @throws IoError for a missing or unreadable file, an unknown extension, a malformed or truncated file,
/// or a file without x, y, z fields.
SURFEL_NAV_CORE_EXPORT std::vector<Eigen::Vector3d> loadCloud(const std::string& path);

/// @brief The same parsers on a file's contents already in memory (`bytes`); the format is chosen by the
/// extension of `name`, which the error messages name. @throws IoError as loadCloud().
SURFEL_NAV_CORE_EXPORT std::vector<Eigen::Vector3d> parseCloud(std::string_view bytes, const std::string& name);

/// @brief Writes points as binary PCD (x, y, z float) or binary PLY (x, y, z double), by extension,
/// through a temporary file. @throws IoError.
SURFEL_NAV_CORE_EXPORT void saveCloud(const std::string& path, const std::vector<Eigen::Vector3d>& points);

}  // namespace surfel_nav
