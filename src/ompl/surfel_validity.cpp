// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/surfel_validity.hpp"

#include <ompl/base/SpaceInformation.h>

#include <cmath>
#include <sstream>
#include <typeinfo>

#include "ompl/se2_values.hpp"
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

bool SurfelMotionValidator::stepAllowed(const ob::State* a, const ob::State* b) const {
  return stepAllowed(a->as<ElevationStateSpace::StateType>()->getZ(), b->as<ElevationStateSpace::StateType>()->getZ());
}

bool SurfelMotionValidator::stepAllowed(double za, double zb) const {
  return std::abs(za - zb) <= trav_->maxStepBetweenChecks();
}

bool SurfelMotionValidator::ownStateChecks() const {
  const ob::StateValidityChecker* checker = si_->getStateValidityChecker().get();
  return checker && typeid(*checker) == typeid(SurfelValidityChecker) &&
         &static_cast<const SurfelValidityChecker*>(checker)->space() == space_ &&
         typeid(*space_) == typeid(ElevationStateSpace);
}

bool SurfelMotionValidator::validStep(const ob::State* s1, const ob::State* s2, double t, const ob::State* prev,
                                      ob::State* cur, bool own) const {
  if (!own || t <= 0.0 || t >= 1.0) {
    space_->interpolate(s1, s2, t, cur);
    return stepAllowed(prev, cur) && si_->isValid(cur);
  }
  // interpolate() and isValid() as one: the SE2 part, then the surface z and the validity from one walk.
  const double z_line = space_->interpolatePlanar(s1, s2, t, cur);
  auto* c = cur->as<ElevationStateSpace::StateType>();
  double z;
  const Validity v = trav_->followedStateValidity(c->getX(), c->getY(), z_line, c->getYaw(), z);
  c->setZ(z);
  return stepAllowed(prev, cur) && space_->satisfiesBounds(cur) && v;
}

bool SurfelMotionValidator::crossSeam(const ob::State* s1, const ob::State* s2, double seam, const ob::State* prev,
                                      double& t_prev, double t, ob::State* out) const {
  // A seam is a stretch inside no occupancy volume (a non-traversable surfel, the body's collision or the
  // bounds are not), ending within one check of where it begins: the state after it becomes `out`, at t_prev.
  const auto off_surface = [&](const ob::State* st) {
    const auto* c = st->as<ElevationStateSpace::StateType>();
    return space_->satisfiesBounds(st) &&
           trav_->stateValidity(c->position(), c->getYaw()).reason == InvalidReason::OffSurface;
  };
  if (!off_surface(out)) return false;
  constexpr int kRefine = 6;  // the seam's ends to 1/64 of the interval they are known in
  ob::State* probe = si_->allocState();
  bool blocked = false;  // a probe found something other than a seam
  const auto valid_at = [&](double u) {
    space_->interpolate(s1, s2, u, probe);
    if (si_->isValid(probe)) return true;
    blocked = blocked || !off_surface(probe);
    return false;
  };
  double begin = t_prev, first_invalid = t;  // the seam begins between them
  for (int r = 0; r < kRefine; ++r) {
    const double mid = 0.5 * (begin + first_invalid);
    (valid_at(mid) ? begin : first_invalid) = mid;
  }
  const double stride = seam / 8.0, limit = std::min(1.0, begin + seam);
  double end = -1.0;
  for (double u = t + stride; !blocked && end < 0.0 && u <= limit + 1e-12; u += stride) {
    if (!valid_at(std::min(u, 1.0))) continue;
    double invalid = u - stride;  // the seam ends between it and u
    end = std::min(u, 1.0);
    for (int r = 0; r < kRefine; ++r) {
      const double mid = 0.5 * (invalid + end);
      (valid_at(mid) ? end : invalid) = mid;
    }
  }
  bool crossed = !blocked && end >= 0.0 && end - begin <= seam;
  if (crossed) {
    space_->interpolate(s1, s2, end, probe);
    crossed = stepAllowed(prev, probe);
  }
  if (crossed) {
    si_->copyState(out, probe);
    t_prev = end;
  }
  si_->freeState(probe);
  return crossed;
}

bool SurfelMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  std::pair<ob::State*, double> unused{nullptr, 0.0};
  return checkMotion(s1, s2, unused);
}

bool SurfelMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                        std::pair<ob::State*, double>& last_valid) const {
  const unsigned int n = steps(s1, s2);
  // A seam narrower than one check (motion_resolution_m) between two occupancy volumes is crossed wherever the
  // checked states fall (crossSeam), as regions() joins such volumes; as a fraction of the motion:
  const double seam =
      trav_->robot().motion_resolution_m / std::max(space_->se2Distance(s1, s2), trav_->robot().motion_resolution_m);
  ob::State* prev = si_->allocState();
  ob::State* cur = si_->allocState();
  si_->copyState(prev, s1);
  double t_prev = 0.0;  // prev's place on the motion
  bool ok = true;
  const bool own = ownStateChecks();
  if (own && space_->motionModel() == MotionModel::SE2) {
    // validStep's states inside the motion as values (the same doubles: detail::interpolateSE2 is
    // interpolatePlanar's): `prev` and `cur` are written only where crossSeam or the caller reads them.
    const detail::StateValues a = detail::valuesOf(s1), b = detail::valuesOf(s2);
    detail::StateValues p = a, c;
    bool prev_written = true;
    for (unsigned int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (t <= t_prev) continue;  // passed already by crossing a seam
      bool valid;
      if (t < 1.0) {
        detail::interpolateSE2(a, b, t, c);
        const double z_line = a.z + t * (b.z - a.z);
        const Validity v = trav_->followedStateValidity(c.x, c.y, z_line, c.yaw, c.z);
        valid = stepAllowed(p.z, c.z) && space_->withinBounds(c.x, c.y, c.yaw, c.z) && v;
        if (!valid) detail::setValues(cur, c);
      } else {  // the end: s2 itself (interpolate() at t = 1)
        c = b;
        si_->copyState(cur, s2);
        valid = stepAllowed(p.z, c.z) && si_->isValid(cur);
      }
      if (valid) {
        t_prev = t;
        p = c;
        prev_written = false;
        continue;
      }
      if (!prev_written) detail::setValues(prev, p);
      if (!crossSeam(s1, s2, seam, prev, t_prev, t, cur)) {
        ok = false;
        break;
      }
      std::swap(prev, cur);  // crossSeam wrote the state after the seam
      p = detail::valuesOf(prev);
      prev_written = true;
    }
  } else {
    for (unsigned int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (t <= t_prev) continue;  // passed already by crossing a seam
      if (validStep(s1, s2, t, prev, cur, own)) {
        t_prev = t;
      } else if (!crossSeam(s1, s2, seam, prev, t_prev, t, cur)) {
        ok = false;
        break;
      }
      std::swap(prev, cur);
    }
  }
  if (ok && guide_)  // both ends: planners check a new edge either way round (from the tree or towards it)
    for (const ob::State* end : {s1, s2}) {
      const SurfacePoint at = trav_->occupant(end->as<ElevationStateSpace::StateType>()->position());
      if (at) guide_->reached(at.surfel);
    }
  if (!ok) {
    last_valid.second = t_prev;
    if (last_valid.first) si_->copyState(last_valid.first, prev);
  }
  si_->freeState(prev);
  si_->freeState(cur);
  return ok;
}

}  // namespace surfel_nav
