// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>
#include "surfel_nav/scenes/export.hpp"

namespace surfel_nav {

/// @brief A start/goal pose pair on a scene's surface, with what physics says about it.
struct SceneQuery {
  std::string name;       ///< e.g. "under_bridge_to_deck".
  Eigen::Vector4d start;  ///< x, y, z (on the ground surface), yaw [rad].
  Eigen::Vector4d goal;   ///< x, y, z (on the ground surface), yaw [rad].
  bool solvable = true;   ///< Whether a robot with the default RobotModel can drive it.
  std::string why;        ///< One line: what the query proves.
};

/// @brief A deterministic synthetic point cloud (z up, metres) and the queries it was built for.
struct Scene {
  std::string name;
  std::vector<Eigen::Vector3d> points;
  std::vector<SceneQuery> queries;
  std::string description;  ///< One line.
};

/// @brief Names of the built-in scenes: flat, ramp_gentle, ramp_steep, hills, pit, bridge, pier, tunnel,
/// rough_patch, rocks, the multi-level structures car_park, footbridge, gallery, spiral (every slab scanned on
/// both faces at its real thickness), pockets (goals behind narrow openings and at a dead end) and lidar_scan (one
/// simulated 64-beam scan from 1.8 m: rings and shadows; its points do not depend on the spacing).
SURFEL_NAV_SCENES_EXPORT std::vector<std::string> sceneNames();

/// @brief Generates scene `name`; the same name, seed and spacing give the same points bit for bit.
/// @param spacing_m Point spacing on surfaces [m]; the scenes are designed for 0.1 m.
/// @throws ParameterError for an unknown name (the message lists the known ones) or spacing <= 0.
SURFEL_NAV_SCENES_EXPORT Scene makeScene(const std::string& name, std::uint64_t seed = 1, double spacing_m = 0.1);

}  // namespace surfel_nav
