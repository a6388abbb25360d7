// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file Point-cloud filters usable on their own: the map's voxel down-sampling, and z quantisation.

#include <Eigen/Core>
#include <vector>
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief Voxel-grid down-sampling, as PCL's VoxelGrid: one point per occupied voxel of side `leaf_m`, the
/// centroid of the voxel's points. The grid is anchored at the cloud's minimum corner; the output is in voxel
/// order (x, then y, then z index), so the same input gives the same output. Non-finite points are dropped. It is
/// the filter SurfelMap::build applies for PreprocessParams::voxel_leaf_m.
/// @throws ParameterError unless leaf_m is finite and > 0; CloudError if the cloud spans more than 2^62 voxels.
SURFEL_NAV_CORE_EXPORT std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points,
                                                                    double leaf_m);

/// @brief Rounds every z to the nearest multiple of `step_m` (halves away from zero), x and y unchanged: a cloud
/// as stored on a height grid of that resolution. Non-finite points are kept as they are.
/// @throws ParameterError unless step_m is finite and > 0.
SURFEL_NAV_CORE_EXPORT std::vector<Eigen::Vector3d> quantizeZ(std::vector<Eigen::Vector3d> points, double step_m);

}  // namespace surfel_nav
