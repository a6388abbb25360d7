// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

#include "surfel_nav/map/surfel.hpp"
#include "surfel_nav/map/surfel_map_params.hpp"
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief The paper's four cost critics (Sec. III-A) and their weighted, range-normalised sum J_s (eq. 6).
/// Stateless apart from its parameters: every method is const and safe to call from many threads.
class SURFEL_NAV_CORE_EXPORT CostCritics {
public:
  /// @throws ParameterError for a range with min > max, a non-finite bound, a negative weight, all weights
  /// zero, or max_cost <= 0.
  explicit CostCritics(const CriticParams& params = {});

  /// @brief Measures the critics of the points (x[i], y[i], z[i]), i < n, against the plane n.p + d = 0 (unit
  /// n, n_z >= 0). Points and plane in the same frame; a frame local to the points keeps float precision.
  /// `height_diff` chooses what hd_s is: the step across the plane (default) or eq. 4's z range. For a cloud
  /// whose heights are quantised with step `z_quantum` (MapStats::z_quantum_m), half a step of every distance
  /// is the grid's: roughness, clearance and step are measured that much smaller (0: exact heights). With
  /// `lowest_distance`, also gives the smallest signed distance n.p + d of the points (below the plane: < 0).
  static CriticValues measure(const Eigen::Vector3f& normal, float d, const float* x, const float* y, const float* z,
                              std::size_t n, HeightDiff height_diff = HeightDiff::PlaneStep, float z_quantum = 0.f,
                              float* lowest_distance = nullptr);

  /// @brief Tilt of a unit normal, max(|atan2(n_x, n_z)|, |atan2(n_y, n_z)|) in degrees (eq. 2).
  static double tiltDeg(const Eigen::Vector3f& normal);

  /// @brief CriticFlag bits of the critics outside their ranges (0: traversable).
  std::uint8_t failedCritics(const CriticValues& c) const;

  /// @brief J_s = M * (w_t t + w_pd pd + w_hd hd + w_gc gc) / (w_t + w_pd + w_hd + w_gc), each critic
  /// normalised to [0, 1] by its range (eq. 6); M for a surfel with any failed critic.
  double cost(const CriticValues& c) const;

  const CriticParams& params() const { return params_; }

  /// @brief Names the failed critics of `flags`, e.g. "tilt, clearance"; empty for 0.
  static std::string describe(std::uint8_t flags);

private:
  CriticParams params_;
};

}  // namespace surfel_nav
