// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/map/surfel_map_params.hpp"

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/parameters.hpp"

namespace surfel_nav {

void SurfelMapParams::validate() const {
  // Ranges and messages: the parameter table (surfel_nav/map/parameters.hpp).
  const auto check = [](const char* key, double v) { parameterInfo(key).check(v); };
  check("map.sampling_voxel_m", sampling_voxel_m);
  check("map.neighbor_radius_m", neighbor_radius_m);
  check("map.disc_radius_m", disc_radius_m);
  check("map.surface_reach_m", surface_reach_m);
  check("robot.elevation_m", elevation_m);  // d_e: the robot's, which the map is built at
  check("map.waffle_step_m", waffle_step_m);
  check("map.volume_thickness_m", volume_thickness_m);
  check("map.ransac_threshold_m", ransac_threshold_m);
  check("map.layer_gap_m", layer_gap_m);
  check("map.min_headroom_m", min_headroom_m);
  if (static_cast<std::uint8_t>(height_diff) > static_cast<std::uint8_t>(HeightDiff::ZRange))
    throw ParameterError("parameter 'map.height_diff' is not a HeightDiff value");
  if (static_cast<std::uint8_t>(plane_fit) > static_cast<std::uint8_t>(PlaneFit::Pca))
    throw ParameterError("parameter 'map.plane_fit' is not a PlaneFit value");
  check("map.ransac_max_iterations", ransac_max_iterations);
  check("map.ransac_confidence", ransac_confidence);
  check("map.min_neighbors", min_neighbors);
  check("map.num_threads", num_threads);
  check("map.preprocess.voxel_leaf_m", preprocess.voxel_leaf_m);
  check("map.preprocess.sor_k", preprocess.sor_k);
  if (preprocess.sor_k > 0) check("map.preprocess.sor_stddev", preprocess.sor_stddev);
  CostCritics{critics};  // validates ranges and weights
}

}  // namespace surfel_nav
