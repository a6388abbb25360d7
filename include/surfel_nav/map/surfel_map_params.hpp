// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <cstddef>
#include <cstdint>
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief Allowed interval of one cost critic; a surfel whose critic leaves it is non-traversable.
struct CriticRange {
  double min = 0.0;
  double max = 1.0;
};

/// @brief How each surfel's plane is fitted to its neighbourhood.
enum class PlaneFit : std::uint8_t {
  Ransac,  ///< RANSAC (the paper's choice) scored by MSAC's truncated quadratic cost, then least squares on inliers.
  Pca,     ///< Least squares (PCA) on all neighbours.
};

/// @brief What the height-difference critic hd_s measures.
enum class HeightDiff : std::uint8_t {
  /// The step across the surface: the range of the neighbours' signed distances to the fitted plane. A step,
  /// kerb or drop-off of height h gives h at any r_s and on any slope; a plain slope gives ~0 (its tilt is the
  /// tilt critic's). The default.
  PlaneStep,
  /// The paper's eq. 4: max z - min z of the neighbourhood. On a slope of angle a it grows as 2 r_s tan(a).
  ZRange,
};

/// @brief Optional clean-up of the raw cloud before the surfels are built.
struct PreprocessParams {
  /// Drop points with a NaN or Inf coordinate. Always on: a map cannot use them.
  bool remove_non_finite = true;
  /// Voxel down-sampling leaf [m]; 0 disables it. Keeps the centroid of each voxel.
  double voxel_leaf_m = 0.0;
  /// Statistical outlier removal: drop points whose mean distance to their `sor_k` neighbours is more than
  /// `sor_stddev` standard deviations above the cloud's mean. `sor_k = 0` disables it.
  int sor_k = 0;
  double sor_stddev = 2.0;
};

/// @brief Cost critic ranges and weights (paper Sec. III-A, eqs. 2-6). Units: tilt in degrees, lengths in m.
struct CriticParams {
  CriticRange tilt_deg{0.0, 20.0};      ///< t_s, max of roll and pitch of the surfel normal (eq. 2).
  CriticRange roughness_m{0.0, 0.08};   ///< pd_s, mean point distance to the surfel plane (eq. 3).
  CriticRange height_diff_m{0.0, 0.5};  ///< hd_s, the step within the neighbourhood (SurfelMapParams::height_diff).
  CriticRange clearance_m{0.0, 0.2};    ///< gc_s, farthest point above the plane along the normal (eq. 5).
  double w_tilt = 0.25;                 ///< w_t of eq. 6.
  double w_roughness = 0.25;            ///< w_pd of eq. 6.
  double w_height_diff = 0.25;          ///< w_hd of eq. 6.
  double w_clearance = 0.25;            ///< w_gc of eq. 6.
  /// M: costs are scaled to [0, M]; a non-traversable surfel gets M.
  double max_cost = 255.0;
};

/// @brief Every parameter of the map build, each with a unit and a default. The accepted values and the full
/// meaning of each are in the parameter table (mapParameterTable(), surfel_nav/map/parameters.hpp; key
/// "map.<member>"). Call `validate()` (the builder does) to get a ParameterError naming the first bad value.
struct SURFEL_NAV_CORE_EXPORT SurfelMapParams {
  PreprocessParams preprocess;
  /// Smallest accepted d_s [m].
  static constexpr double kMinSamplingVoxel = 1e-3;
  /// d_s: voxel size of the uniform sampling that gives the surfel centres [m]; at least kMinSamplingVoxel.
  double sampling_voxel_m = 0.2;
  /// r_s (neighbourhood): radius around each centre whose original points fit the surfel's plane [m].
  double neighbor_radius_m = 0.6;
  /// Surfel disc radius [m]; <= 0 means d_s / 2, the paper's choice.
  double disc_radius_m = 0.0;
  /// Fewer neighbours than this and the surfel is marked TooFewPoints (non-traversable, cost M).
  int min_neighbors = 8;
  PlaneFit plane_fit = PlaneFit::Ransac;
  /// RANSAC inlier threshold: point-to-plane distance [m].
  double ransac_threshold_m = 0.05;
  /// RANSAC upper bound on iterations; it stops earlier once `ransac_confidence` is reached.
  int ransac_max_iterations = 64;
  double ransac_confidence = 0.999;
  CriticParams critics;
  /// What hd_s measures: the step across the fitted plane (default) or the paper's z range (eq. 4).
  HeightDiff height_diff = HeightDiff::PlaneStep;
  /// Vertical gap that separates two surfaces over the same x, y [m]. In each column (d_s wide) of a surfel's
  /// neighbourhood, points below the surfel's own surface across an empty gap wider than this (a slab's
  /// underside, the road under a deck, the floor under a gallery) belong to another surface: they leave the
  /// plane fit and the critics. Material above the surface across such a gap is a ceiling (min_headroom_m).
  double layer_gap_m = 0.08;
  /// Free height a surfel needs above it [m]: a surfel with material directly above it (within the d_s cell,
  /// across a gap of layer_gap_m) closer than this is a ceiling, flagged kNoHeadroom. 0 disables the flag.
  /// RobotModel::mapParams() sets it to the robot's height.
  double min_headroom_m = 1.0;
  /// Headroom is measured up to max(min_headroom_m, this) above each surfel [m]; robots taller than
  /// headroomSearch() need a map built with their mapParams().
  static constexpr double kHeadroomSearchM = 2.0;
  /// d_e: elevation of the surfel layer above the surface along the normal (paper eq. 7) [m].
  double elevation_m = 0.2;
  /// s_size: step between stacked surfels of the "waffle" occupancy volume [m].
  double waffle_step_m = 0.05;
  /// Thickness of the occupancy volume along the normal, centred on the elevated surfel [m].
  double volume_thickness_m = 0.4;
  /// Lateral reach of a surfel's occupancy volume when asking "which surfel is this point on" [m]; <= 0 means
  /// d_s. Surfels are about d_s apart, so discs of radius d_s/2 leave gaps at the corners of the sampling
  /// grid; the surface of the map is the union of the surfels' nearest-surfel cells within this reach.
  double surface_reach_m = 0.0;
  /// Worker threads for the build; 0 means all cores (OpenMP). The result does not depend on it.
  int num_threads = 0;
  /// Refuse, before allocating, a build whose estimated memory exceeds this [bytes]; 0 means no limit.
  std::size_t memory_limit_bytes = 0;

  double discRadius() const { return disc_radius_m > 0.0 ? disc_radius_m : 0.5 * sampling_voxel_m; }
  double surfaceReach() const { return surface_reach_m > 0.0 ? surface_reach_m : sampling_voxel_m; }
  double headroomSearch() const { return min_headroom_m > kHeadroomSearchM ? min_headroom_m : kHeadroomSearchM; }

  /// Throws ParameterError naming the offending parameter and value.
  void validate() const;
};

}  // namespace surfel_nav
