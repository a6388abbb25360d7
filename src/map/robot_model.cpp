// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/map/robot_model.hpp"

#include <cmath>
#include <sstream>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/parameters.hpp"

namespace surfel_nav {

std::string toString(MotionModel m) {
  switch (m) {
    case MotionModel::SE2: return "se2";
    case MotionModel::Dubins: return "dubins";
    case MotionModel::ReedsShepp: return "reeds_shepp";
  }
  return "?";
}

MotionModel parseMotionModel(const std::string& name) {
  if (name == "se2") return MotionModel::SE2;
  if (name == "dubins") return MotionModel::Dubins;
  if (name == "reeds_shepp" || name == "reedsshepp") return MotionModel::ReedsShepp;
  throw ParameterError("unknown motion model '" + name + "'; known models: se2, dubins, reeds_shepp");
}

SurfelMapParams RobotModel::mapParams(SurfelMapParams base) const {
  base.critics = critics;
  base.elevation_m = elevation_m;
  base.min_headroom_m = height_m;
  return base;
}

RobotModel RobotModel::fromMapParams(const SurfelMapParams& p) {
  RobotModel robot;
  robot.critics = p.critics;
  robot.elevation_m = p.elevation_m;
  robot.height_m = p.min_headroom_m;
  return robot;
}

void RobotModel::validate() const {
  // Ranges and messages: the parameter table (surfel_nav/map/parameters.hpp).
  const auto check = [](const char* key, double v) { parameterInfo(key).check(v); };
  check("robot.length_m", length_m);
  check("robot.width_m", width_m);
  check("robot.height_m", height_m);
  check("robot.max_step_m", max_step_m);
  check("robot.motion_resolution_m", motion_resolution_m);
  if (motion_model != MotionModel::SE2) check("robot.turning_radius_m", turning_radius_m);
  check("robot.elevation_m", elevation_m);
  CostCritics{critics};
  if (check_body && !(height_m > groundClearance()))
    throw ParameterError("robot height_m must exceed its ground clearance (critics.clearance_m.max)");
}

}  // namespace surfel_nav
