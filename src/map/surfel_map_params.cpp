// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/map/surfel_map_params.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/cost_critics.hpp"

namespace surfel_nav {
namespace {

void requirePositive(const char* name, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream m;
    m << "parameter '" << name << "' must be finite and > 0, got " << v;
    throw ParameterError(m.str());
  }
}

void requireNonNegative(const char* name, double v) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream m;
    m << "parameter '" << name << "' must be finite and >= 0, got " << v;
    throw ParameterError(m.str());
  }
}

/// Lengths beyond the largest map extent (100 km) are refused: in the float local frame they would become
/// infinite cells and NaN column indices.
void requireAtMostMapExtent(const char* name, double v) {
  if (v > detail::kMaxLocalExtent) {
    std::ostringstream m;
    m << "parameter '" << name << "' must be <= " << detail::kMaxLocalExtent << " m (the largest map extent), got " << v;
    throw ParameterError(m.str());
  }
}

}  // namespace

void SurfelMapParams::validate() const {
  requirePositive("sampling_voxel_m (d_s)", sampling_voxel_m);
  requirePositive("neighbor_radius_m (r_s)", neighbor_radius_m);
  // Below a millimetre the float local frame (about 8 mm resolution 100 km from its origin) cannot hold
  // the voxel, and the z voxel index of a 100 km tall cloud would not fit an int.
  if (sampling_voxel_m < kMinSamplingVoxel) {
    std::ostringstream m;
    m << "parameter 'sampling_voxel_m (d_s)' must be >= " << kMinSamplingVoxel << " m, got " << sampling_voxel_m;
    throw ParameterError(m.str());
  }
  if (!std::isfinite(disc_radius_m)) throw ParameterError("parameter 'disc_radius_m' must be finite");
  if (!std::isfinite(surface_reach_m)) throw ParameterError("parameter 'surface_reach_m' must be finite");
  requireNonNegative("elevation_m (d_e)", elevation_m);
  requirePositive("waffle_step_m (s_size)", waffle_step_m);
  requirePositive("volume_thickness_m", volume_thickness_m);
  requirePositive("ransac_threshold_m", ransac_threshold_m);
  requirePositive("layer_gap_m", layer_gap_m);
  requireNonNegative("min_headroom_m", min_headroom_m);
  if (static_cast<std::uint8_t>(height_diff) > static_cast<std::uint8_t>(HeightDiff::ZRange))
    throw ParameterError("parameter 'height_diff' is not a HeightDiff value");
  if (ransac_max_iterations < 1)
    throw ParameterError("parameter 'ransac_max_iterations' must be >= 1, got " + std::to_string(ransac_max_iterations));
  if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0))
    throw ParameterError("parameter 'ransac_confidence' must be in (0, 1), got " + std::to_string(ransac_confidence));
  if (min_neighbors < 3)
    throw ParameterError("parameter 'min_neighbors' must be >= 3 (a plane needs 3 points), got " +
                         std::to_string(min_neighbors));
  if (num_threads < 0) throw ParameterError("parameter 'num_threads' must be >= 0, got " + std::to_string(num_threads));
  requireNonNegative("preprocess.voxel_leaf_m", preprocess.voxel_leaf_m);
  if (preprocess.sor_k < 0) throw ParameterError("parameter 'preprocess.sor_k' must be >= 0");
  if (preprocess.sor_k > 0) requirePositive("preprocess.sor_stddev", preprocess.sor_stddev);
  for (const auto& [name, v] : {std::pair<const char*, double>{"sampling_voxel_m (d_s)", sampling_voxel_m},
                                {"neighbor_radius_m (r_s)", neighbor_radius_m},
                                {"disc_radius_m", disc_radius_m},
                                {"surface_reach_m", surface_reach_m},
                                {"elevation_m (d_e)", elevation_m},
                                {"waffle_step_m (s_size)", waffle_step_m},
                                {"volume_thickness_m", volume_thickness_m},
                                {"ransac_threshold_m", ransac_threshold_m},
                                {"layer_gap_m", layer_gap_m},
                                {"min_headroom_m", min_headroom_m},
                                {"preprocess.voxel_leaf_m", preprocess.voxel_leaf_m}})
    requireAtMostMapExtent(name, v);
  CostCritics{critics};  // validates ranges and weights
}

}  // namespace surfel_nav
