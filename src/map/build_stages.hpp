// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// The map build as named stages, in the order SurfelMap::build runs them (paper Sec. III-A):
//   preprocessCloud  filtering (optional), finite points, bounds, the cloud's checks
//   localOrigin      the local frame
//   gridPoints       the points into columns of d_s, in the local frame
//   sampleCentres    one surfel centre per occupied d_s voxel
//   fitSurfels       plane, measured critics and headroom of each surfel, on its own surface's points
//   judgeSurfels     traversability and cost of each surfel for a robot (the build-time one here)
//   finalize         the query index (surfel_map_impl.hpp)
// Each is a function of its inputs: the same inputs give the same output, bit for bit, for any thread count.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "map/column_grid.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/surfel.hpp"
#include "surfel_nav/map/surfel_map_params.hpp"

namespace surfel_nav::detail {

/// The cloud after preprocessing: its finite points (read in place from the input when nothing filtered
/// them) and their bounds.
struct PreparedCloud {
  const std::vector<Eigen::Vector3d>* points = nullptr;  ///< the input, or `filtered`
  std::vector<Eigen::Vector3d> filtered;                 ///< the filtered cloud (voxel / outlier filter only)
  std::vector<std::uint32_t> finite_index;               ///< indices of the finite points, when some are not
  std::size_t used = 0;                                  ///< finite points
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  ///< their bounds

  const Eigen::Vector3d& finitePoint(std::size_t i) const {
    return finite_index.empty() ? (*points)[i] : (*points)[finite_index[i]];
  }
};

/// Stage preprocess: the optional voxel and outlier filters, then the finite points and their bounds.
/// @throws CloudError for no finite point, fewer than 3, a cloud wider than the local frame can hold, or one
/// over `memory_limit_bytes`.
PreparedCloud preprocessCloud(const std::vector<Eigen::Vector3d>& points, const SurfelMapParams& params);

/// Stage local frame: its origin is the floor of the cloud's minimum corner.
Eigen::Vector3d localOrigin(const PreparedCloud& cloud);

/// Stage grid: the finite points in the local frame (float), in columns of d_s (pointColumnSize). Releases
/// the cloud's filtered copy. @throws CloudError for identical or collinear points.
void gridPoints(PreparedCloud& cloud, const Eigen::Vector3d& origin, const SurfelMapParams& params, ColumnGrid& grid);

/// Stage sample centres (uniform sampling): in each occupied voxel of side d_s, the point nearest the
/// voxel's centre, local frame; in column order, then z.
std::vector<Eigen::Vector3f> sampleCentres(const ColumnGrid& grid, float ds);

/// Stage fit: for each centre, the plane of its own surface's points within r_s (least squares or RANSAC;
/// on a height lattice over a wider disc), the four critics measured against it (eqs. 2-5) and the free
/// height above it. `surfels[i].failed` is kTooFewPoints where no plane could be fitted, 0 otherwise;
/// costs are left to judgeSurfels. `progress(fraction)` is called between slices of the work, outside any
/// parallel region, so that it may throw.
void fitSurfels(const ColumnGrid& grid, const std::vector<Eigen::Vector3f>& centres, const Eigen::Vector3d& origin,
                const SurfelMapParams& params, double z_quantum_m, std::vector<Surfel>& surfels,
                const std::function<void(double)>& progress);

/// What one robot makes of one surfel: the CriticFlag bits that refuse it (0: traversable) and its cost J
/// (eq. 6; M when refused). Surfels without a plane stay refused. The one judgement of the library: the
/// build (for the build-time robot) and Traversability (for any robot) both call it.
struct Judgement {
  std::uint8_t failed = 0;
  float cost = 0.f;
};
Judgement judgeSurfel(const Surfel& s, const CostCritics& critics, double robot_height_m);

/// Stage critics: judgeSurfel for every surfel, stored in Surfel::failed / cost (the build-time robot:
/// params.critics and min_headroom_m).
void judgeSurfels(std::vector<Surfel>& surfels, const SurfelMapParams& params);

}  // namespace surfel_nav::detail
