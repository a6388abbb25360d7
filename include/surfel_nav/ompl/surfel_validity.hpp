// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <memory>
#include <string>

#include "surfel_nav/ompl/elevation_state_space.hpp"
#include "surfel_nav/ompl/export.hpp"
#include "surfel_nav/ompl/route_guide.hpp"

namespace surfel_nav {

// Validity and InvalidReason: surfel_nav/map/traversability.hpp (the motion rule is the core's).

/// @brief Valid only inside the space's bounds and Traversability::stateValidity: inside the occupancy volume of a
/// surfel traversable for the robot; optionally the robot body (a box of footprint x [ground clearance, height] on
/// the surfel, oriented by its normal and the heading) must hold no cloud point. Thread-safe (const, no scratch
/// state).
class SURFEL_NAV_OMPL_EXPORT SurfelValidityChecker : public ompl::base::StateValidityChecker {
public:
  explicit SurfelValidityChecker(const ompl::base::SpaceInformationPtr& si);
  bool isValid(const ompl::base::State* state) const override;
  Validity explain(const ompl::base::State* state) const;
  /// Explains a world point with heading (used to report why a start or goal is refused).
  Validity explain(const Eigen::Vector3d& p, double yaw, bool check_bounds = false) const;
  const ElevationStateSpace& space() const { return *space_; }

private:
  const ElevationStateSpace* space_;
  const Traversability* trav_;
};

/// @brief Checks motions state by state every `motion_resolution_m` metres along the terrain-following
/// interpolation (not a fraction of the space's extent), and refuses a motion that jumps between layers or
/// climbs / drops a step higher than the robot's `max_step_m` between consecutive checked states: the rule of
/// Traversability (motionSteps, maxStepBetweenChecks), which its regions() follow too. A seam between
/// occupancy volumes (states inside none, e.g. between the rings of a lidar scan) at most one check long is
/// crossed wherever the checked states fall along it, as regions() joins volumes that close.
/// Thread-safe: states are allocated per call, and OMPL's valid/invalid motion counters (plain integers in
/// OMPL 1.5, a data race under PRM's threads) are left untouched.
class SURFEL_NAV_OMPL_EXPORT SurfelMotionValidator : public ompl::base::MotionValidator {
public:
  explicit SurfelMotionValidator(const ompl::base::SpaceInformationPtr& si);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;
  /// Number of checked steps for the motion s1 -> s2.
  unsigned int steps(const ompl::base::State* s1, const ompl::base::State* s2) const;
  /// Largest z change allowed between consecutive checked states.
  double maxStepBetweenChecks() const { return trav_->maxStepBetweenChecks(); }
  /// Reports the end of every valid motion to `guide` (RouteGuide::reached; null: to none). Each valid motion
  /// of a tree grown from the start ends in that tree, so the guide learns how far along its route the tree
  /// is. Set between solves, not during one.
  void reportProgressTo(std::shared_ptr<const RouteGuide> guide) { guide_ = std::move(guide); }

private:
  bool stepAllowed(const ompl::base::State* a, const ompl::base::State* b) const;
  /// The same for the heights of two consecutive checked states.
  bool stepAllowed(double za, double zb) const;
  /// Whether the state checks are this library's own (a SurfelValidityChecker on this space, whose
  /// interpolate() is ElevationStateSpace's): then a state's surface and validity come from one walk.
  bool ownStateChecks() const;
  /// Puts the state at t of s1 -> s2 in `cur`: whether it is valid and a step from `prev` allowed
  /// (`own`: ownStateChecks(), the same answer from Traversability::followedStateValidity).
  bool validStep(const ompl::base::State* s1, const ompl::base::State* s2, double t, const ompl::base::State* prev,
                 ompl::base::State* cur, bool own) const;
  /// The motion s1 -> s2 found `out` (at t) invalid after the valid `prev` (at t_prev): whether that is a seam
  /// between occupancy volumes (OffSurface) shorter than `seam` (a fraction of the motion); if so `out` becomes
  /// the first valid state after it and t_prev its place.
  bool crossSeam(const ompl::base::State* s1, const ompl::base::State* s2, double seam, const ompl::base::State* prev,
                 double& t_prev, double t, ompl::base::State* out) const;
  const ElevationStateSpace* space_;
  const Traversability* trav_;
  std::shared_ptr<const RouteGuide> guide_;
};

}  // namespace surfel_nav
