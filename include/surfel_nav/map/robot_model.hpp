// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <cstdint>
#include <string>

#include "surfel_nav/map/surfel_map_params.hpp"
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief The SE2 part of the elevation state space (paper Fig. "elevation state-space").
enum class MotionModel : std::uint8_t {
  SE2,         ///< Omnidirectional or differential drive: straight segments, turning on the spot.
  Dubins,      ///< Ackermann, forward only, minimum turning radius.
  ReedsShepp,  ///< Ackermann with reverse, minimum turning radius.
};

/// "se2", "dubins", "reeds_shepp"; parseMotionModel() throws ParameterError for anything else.
SURFEL_NAV_CORE_EXPORT std::string toString(MotionModel m);
SURFEL_NAV_CORE_EXPORT MotionModel parseMotionModel(const std::string& name);

/// @brief Every physical and kinematic parameter of the robot, in one place. Lengths in metres. Accepted values
/// and meanings: robotParameterTable() (surfel_nav/map/parameters.hpp; key "robot.<member>").
struct SURFEL_NAV_CORE_EXPORT RobotModel {
  MotionModel motion_model = MotionModel::SE2;
  double turning_radius_m = 2.0;  ///< Dubins / Reeds-Shepp minimum turning radius.
  double length_m = 1.0;          ///< Footprint along the heading.
  double width_m = 0.6;           ///< Footprint across the heading.
  double height_m = 1.0;          ///< Top of the body above the ground; less headroom is a ceiling (kNoHeadroom).
  /// Critic ranges and weights the robot accepts; `critics.clearance_m.max` is its ground clearance (the
  /// underside of the body above the ground) and `critics.tilt_deg.max` its max roll / pitch.
  CriticParams critics;
  /// d_e: height of the robot's reference point (its state) above the ground along the normal (eq. 7).
  double elevation_m = 0.2;
  /// Highest step a motion may climb or drop between two checked states; also refuses jumps between layers.
  double max_step_m = 0.15;
  /// Distance between states checked along a motion [m] (not a fraction of the map as in OMPL).
  double motion_resolution_m = 0.05;
  /// Check that the body box (footprint x [clearance, height]) placed on the surfel holds no cloud point.
  bool check_body = false;

  double groundClearance() const { return critics.clearance_m.max; }
  double maxTiltDeg() const { return critics.tilt_deg.max; }

  /// Map parameters whose critic ranges, weights, d_e and min_headroom_m (its height) are this robot's
  /// (everything else from `base`).
  SurfelMapParams mapParams(SurfelMapParams base = {}) const;

  /// The robot a map was built for (the inverse of mapParams()): critic ranges and weights, d_e, and the
  /// height min_headroom_m of `p`; everything else default. Traversability(map, fromMapParams(map.params()))
  /// judges each surfel as Surfel::failed / cost do.
  static RobotModel fromMapParams(const SurfelMapParams& p);

  /// @throws ParameterError naming the first invalid value.
  void validate() const;
};

}  // namespace surfel_nav
