// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace surfel_nav {

/// @brief Bits of Surfel::failed: which critic left its range (or why no critic could be computed).
enum CriticFlag : std::uint8_t {
  kTiltFailed = 1u << 0,
  kRoughnessFailed = 1u << 1,
  kHeightDiffFailed = 1u << 2,
  kClearanceFailed = 1u << 3,
  kTooFewPoints = 1u << 4,  ///< fewer than `min_neighbors` points, or no plane could be fitted.
  kNoHeadroom = 1u << 5,    ///< material directly above, closer than the robot's height: a ceiling, not a floor.
};

/// @brief kNoHeadroom when a surfel's free height above it is below what the robot needs (`needed_m`, its
/// height; 0 never flags).
inline std::uint8_t headroomFlag(float headroom_m, double needed_m) {
  return headroom_m < needed_m ? static_cast<std::uint8_t>(kNoHeadroom) : std::uint8_t{0};
}

/// @brief The four critics of one surfel (paper eqs. 2-5).
struct CriticValues {
  double tilt_deg = 0.0;       ///< t_s
  double roughness_m = 0.0;    ///< pd_s
  double height_diff_m = 0.0;  ///< hd_s
  double clearance_m = 0.0;    ///< gc_s
};

/// @brief A surface element: centre v_s, unit normal n_s, critics and cost J_s (paper Sec. III).
struct Surfel {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   ///< v_s, world frame [m].
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  ///< n_s, unit, oriented with n_z >= 0.
  float tilt_deg = 0.f;
  float roughness_m = 0.f;
  float height_diff_m = 0.f;
  float clearance_m = 0.f;
  /// J_s in [0, M], M when non-traversable, for the robot the map was built for (SurfelMapParams::critics
  /// and min_headroom_m): what the cost cloud shows. A robot's own judgement of the same measured critics:
  /// Traversability.
  float cost = 0.f;
  std::uint32_t num_neighbors = 0;  ///< Points within r_s used for the fit.
  std::uint8_t failed = 0;          ///< CriticFlag bits for the build-time robot (see `cost`); 0: traversable.
  /// Free height above the surface: distance along the normal to the lowest material directly above it
  /// (across a gap of layer_gap_m), at most SurfelMapParams::headroomSearch() (nothing found below that).
  float headroom_m = 0.f;

  bool traversable() const { return failed == 0; }
  CriticValues critics() const { return {tilt_deg, roughness_m, height_diff_m, clearance_m}; }
};

}  // namespace surfel_nav
