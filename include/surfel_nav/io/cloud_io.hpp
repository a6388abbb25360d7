// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace surfel_nav {

/// @brief Reads the x, y, z fields (float or double) of a PCD (any PCL encoding) or PLY file, chosen by
/// extension. Non-finite points are kept (the map build drops them).
/// @throws IoError for a missing or unreadable file, an unknown extension, a malformed or truncated file,
/// or a file without x, y, z fields.
std::vector<Eigen::Vector3d> loadCloud(const std::string& path);

/// @brief Writes points as binary PCD (x, y, z float) or binary PLY (x, y, z double), by extension,
/// through a temporary file. @throws IoError.
void saveCloud(const std::string& path, const std::vector<Eigen::Vector3d>& points);

}  // namespace surfel_nav
