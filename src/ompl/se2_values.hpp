// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// An elevation state's values (x, y, yaw of the SE2 part, z) and the SE2 model's interpolation on them: what
// ElevationStateSpace::interpolatePlanar and the motion check compute, in one place so that both give the
// same doubles.
#pragma once

#include <cmath>

#include "surfel_nav/ompl/elevation_state_space.hpp"

namespace surfel_nav::detail {

struct StateValues {
  double x, y, yaw, z;
};

inline StateValues valuesOf(const ompl::base::State* s) {
  const auto* e = s->as<ElevationStateSpace::StateType>();
  const auto* se2 = e->as<ompl::base::SE2StateSpace::StateType>(0);
  return {se2->getX(), se2->getY(), se2->getYaw(), e->getZ()};
}

inline void setValues(ompl::base::State* s, const StateValues& v) {
  auto* e = s->as<ElevationStateSpace::StateType>();
  auto* se2 = e->as<ompl::base::SE2StateSpace::StateType>(0);
  se2->setXY(v.x, v.y);
  se2->setYaw(v.yaw);
  e->setZ(v.z);
}

/// The SE2 part at t of a -> b by OMPL 1.5's RealVectorStateSpace and SO2StateSpace::interpolate, their
/// operations in their order (x, y, yaw of `out`; its z is left alone).
inline void interpolateSE2(const StateValues& a, const StateValues& b, double t, StateValues& out) {
  out.x = a.x + (b.x - a.x) * t;
  out.y = a.y + (b.y - a.y) * t;
  double diff = b.yaw - a.yaw, yaw;
  if (std::fabs(diff) <= M_PI) {
    yaw = a.yaw + diff * t;
  } else {
    diff = diff > 0.0 ? 2.0 * M_PI - diff : -2.0 * M_PI - diff;
    yaw = a.yaw - diff * t;
    if (yaw > M_PI)
      yaw -= 2.0 * M_PI;
    else if (yaw < -M_PI)
      yaw += 2.0 * M_PI;
  }
  out.yaw = yaw;
}

}  // namespace surfel_nav::detail
