// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <mutex>

#include "surfel_nav/ompl/elevation_state_space.hpp"
#include "surfel_nav/ompl/export.hpp"

namespace surfel_nav {

/// @brief A goal pose with a position and a heading tolerance: a state satisfies it when its 3-D distance to the
/// goal position is at most `tolerance_m` and its heading within ± `heading_tolerance_rad` of the goal's (at
/// least pi: any heading). Goal states are sampled at the goal position with headings spread over a tolerance
/// under pi, so that Dubins and Reeds-Shepp planners can arrive at any allowed heading; with any heading allowed
/// the one goal state is the goal pose itself (as OMPL's GoalState: the seeded planners then make the same
/// choices on a shifted copy of a map, Determinism.UtmOffsetGivesTheSamePathsShifted). Thread-safe.
class SURFEL_NAV_OMPL_EXPORT SurfelGoal : public ompl::base::GoalSampleableRegion {
public:
  /// @param goal x, y, z on its elevated layer, yaw (a valid state: SurfelPlanner::snap).
  SurfelGoal(const ompl::base::SpaceInformationPtr& si, const Eigen::Vector4d& goal, double tolerance_m,
             double heading_tolerance_rad);

  bool isSatisfied(const ompl::base::State* st) const override;
  bool isSatisfied(const ompl::base::State* st, double* distance) const override;
  /// The position gap, plus the heading's excess over the tolerance weighted by the turning radius (Dubins,
  /// Reeds-Shepp) or 0.5 m/rad (SE2, OMPL's SO2 weight): 0 inside the goal.
  double distanceGoal(const ompl::base::State* st) const override;
  void sampleGoal(ompl::base::State* st) const override;
  /// 16 headings spread over a tolerance in (0, pi), else 1.
  unsigned int maxSampleCount() const override;

  const Eigen::Vector4d& pose() const { return goal_; }
  double positionGap(const ompl::base::State* st) const;
  /// |heading - goal heading| in [0, pi].
  double headingGap(const ompl::base::State* st) const;

private:
  bool spreadsHeadings() const;
  Eigen::Vector4d goal_;
  double heading_tolerance_;
  double heading_weight_;
  mutable std::mutex mutex_;
  mutable ompl::RNG rng_;
};

}  // namespace surfel_nav
