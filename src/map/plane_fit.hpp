// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "surfel_nav/map/surfel_map_params.hpp"

namespace surfel_nav::detail {

/// Plane n.x + d = 0 with unit n oriented n_z >= 0 (the orientation rule: normals point up; an exactly
/// vertical plane points towards +x, then +y).
struct Plane {
  bool ok = false;  ///< false when the points are too few or degenerate (collinear / identical).
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.f;
};

/// Least squares (PCA) plane of pts[i] for which use[i] != 0 (all when `use` is null).
Plane fitPlanePca(const Eigen::Vector3f* pts, std::size_t n, const std::uint8_t* use = nullptr);

/// RANSAC plane (3-point hypotheses, adaptive iteration count) refined by least squares on its inliers.
/// `seed` makes it deterministic per surfel whatever thread runs it; `scratch` avoids allocations.
Plane fitPlaneRansac(const Eigen::Vector3f* pts, std::size_t n, const SurfelMapParams& params, std::uint64_t seed,
                     std::vector<std::uint8_t>& scratch);

/// Orients n so that n_z >= 0 (ties: n_x >= 0, then n_y >= 0) and flips d with it.
void orientUp(Plane& plane);

}  // namespace surfel_nav::detail
