// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/surfel_validity.hpp"

#include <ompl/base/SpaceInformation.h>

#include <cmath>
#include <sstream>

#include "surfel_nav/errors.hpp"

namespace ob = ompl::base;

namespace surfel_nav {

namespace {
const ElevationStateSpace* elevationSpace(const ob::SpaceInformationPtr& si) {
  const auto* space = dynamic_cast<const ElevationStateSpace*>(si->getStateSpace().get());
  if (!space) throw ParameterError("surfel_nav validity and motion checking need an ElevationStateSpace");
  return space;
}
}  // namespace

SurfelValidityChecker::SurfelValidityChecker(const ob::SpaceInformationPtr& si)
    : ob::StateValidityChecker(si), space_(elevationSpace(si)), trav_(&space_->traversability()) {}

bool SurfelValidityChecker::isValid(const ob::State* state) const {
  if (!space_->satisfiesBounds(state)) return false;
  const auto* s = state->as<ElevationStateSpace::StateType>();
  return static_cast<bool>(explain(s->position(), s->getYaw(), false));
}

Validity SurfelValidityChecker::explain(const ob::State* state) const {
  const auto* s = state->as<ElevationStateSpace::StateType>();
  if (!space_->satisfiesBounds(state)) return {InvalidReason::OutOfBounds, 0, SurfacePoint::kNone};
  return explain(s->position(), s->getYaw(), false);
}

Validity SurfelValidityChecker::explain(const Eigen::Vector3d& p, double yaw, bool check_bounds) const {
  if (!p.allFinite() || !std::isfinite(yaw)) return {InvalidReason::OutOfBounds, 0, SurfacePoint::kNone};
  if (check_bounds) {
    ob::State* st = space_->allocState();
    st->as<ElevationStateSpace::StateType>()->setXYZYaw(p.x(), p.y(), p.z(), yaw);
    const bool inside = space_->satisfiesBounds(st);
    space_->freeState(st);
    if (!inside) return {InvalidReason::OutOfBounds, 0, SurfacePoint::kNone};
  }
  return trav_->stateValidity(p, yaw);
}

SurfelMotionValidator::SurfelMotionValidator(const ob::SpaceInformationPtr& si)
    : ob::MotionValidator(si), space_(elevationSpace(si)), trav_(&space_->traversability()) {}

unsigned int SurfelMotionValidator::steps(const ob::State* s1, const ob::State* s2) const {
  return trav_->motionSteps(space_->se2Distance(s1, s2), s1->as<ElevationStateSpace::StateType>()->getZ() -
                                                             s2->as<ElevationStateSpace::StateType>()->getZ());
}

bool SurfelMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  std::pair<ob::State*, double> unused{nullptr, 0.0};
  return checkMotion(s1, s2, unused);
}

bool SurfelMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                        std::pair<ob::State*, double>& last_valid) const {
  const unsigned int n = steps(s1, s2);
  ob::State* prev = si_->allocState();
  ob::State* cur = si_->allocState();
  si_->copyState(prev, s1);
  bool ok = true;
  unsigned int k = 1;
  for (; k <= n; ++k) {
    space_->interpolate(s1, s2, static_cast<double>(k) / n, cur);
    const double dz = std::abs(cur->as<ElevationStateSpace::StateType>()->getZ() -
                               prev->as<ElevationStateSpace::StateType>()->getZ());
    if (dz > trav_->maxStepBetweenChecks() || !si_->isValid(cur)) {
      ok = false;
      break;
    }
    std::swap(prev, cur);
  }
  if (ok && guide_)  // both ends: planners check a new edge either way round (from the tree or towards it)
    for (const ob::State* end : {s1, s2}) {
      const SurfacePoint at = trav_->occupant(end->as<ElevationStateSpace::StateType>()->position());
      if (at) guide_->reached(at.surfel);
    }
  if (!ok) {
    last_valid.second = static_cast<double>(k - 1) / n;
    if (last_valid.first) si_->copyState(last_valid.first, prev);
  }
  si_->freeState(prev);
  si_->freeState(cur);
  return ok;
}

}  // namespace surfel_nav
