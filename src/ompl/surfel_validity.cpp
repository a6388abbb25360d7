// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/surfel_validity.hpp"

#include <ompl/base/SpaceInformation.h>

#include <cmath>
#include <sstream>

#include "surfel_nav/errors.hpp"

namespace ob = ompl::base;

namespace surfel_nav {

std::string Validity::describe() const {
  switch (reason) {
    case InvalidReason::None: return "valid";
    case InvalidReason::OutOfBounds: return "outside the map bounds";
    case InvalidReason::OffSurface: return "off the surface (not inside any surfel's occupancy volume)";
    case InvalidReason::NonTraversable: return "non-traversable surfel (" + CostCritics::describe(failed_critics) + ")";
    case InvalidReason::BodyCollision: return "the robot body collides with the cloud (low ceiling or obstacle)";
  }
  return "?";
}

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
  Validity v;
  if (!p.allFinite() || !std::isfinite(yaw)) return {InvalidReason::OutOfBounds, 0, SurfacePoint::kNone};
  if (check_bounds) {
    ob::State* st = space_->allocState();
    st->as<ElevationStateSpace::StateType>()->setXYZYaw(p.x(), p.y(), p.z(), yaw);
    const bool inside = space_->satisfiesBounds(st);
    space_->freeState(st);
    if (!inside) return {InvalidReason::OutOfBounds, 0, SurfacePoint::kNone};
  }
  const SurfacePoint occ = trav_->occupant(p);
  if (!occ) return {InvalidReason::OffSurface, 0, SurfacePoint::kNone};
  v.surfel = occ.surfel;
  if (!trav_->traversable(occ.surfel)) {
    v.reason = InvalidReason::NonTraversable;
    v.failed_critics = trav_->failed(occ.surfel);
    return v;
  }
  const RobotModel& robot = trav_->robot();
  if (robot.check_body) {
    // Body box: footprint x [ground clearance, height] above the ground under the state, axes = (heading
    // projected on the surfel plane, normal x heading, normal).
    const Eigen::Vector3d n = trav_->map().surfel(occ.surfel).normal.cast<double>();
    const Eigen::Vector3d ground = occ.position - robot.elevation_m * n;
    const Eigen::Vector3d h(std::cos(yaw), std::sin(yaw), 0.0);
    Eigen::Vector3d ax = h - h.dot(n) * n;
    if (ax.norm() < 1e-9) ax = Eigen::Vector3d::UnitX();
    ax.normalize();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = ax;
    pose.linear().col(1) = n.cross(ax);
    pose.linear().col(2) = n;
    const double clearance = robot.groundClearance(), body = robot.height_m - clearance;
    pose.translation() = ground + n * (clearance + 0.5 * body);
    if (trav_->map().anyPointInBox(pose, {0.5 * robot.length_m, 0.5 * robot.width_m, 0.5 * body}))
      v.reason = InvalidReason::BodyCollision;
  }
  return v;
}

SurfelMotionValidator::SurfelMotionValidator(const ob::SpaceInformationPtr& si)
    : ob::MotionValidator(si), space_(elevationSpace(si)) {
  const RobotModel& robot = space_->traversability().robot();
  resolution_ = robot.motion_resolution_m;
  // Between two checks the ground may rise by a step plus the slope the robot may climb over one step.
  max_dz_ = robot.max_step_m + resolution_ * std::tan(robot.maxTiltDeg() * M_PI / 180.0);
}

unsigned int SurfelMotionValidator::steps(const ob::State* s1, const ob::State* s2) const {
  const double dz =
      std::abs(s1->as<ElevationStateSpace::StateType>()->getZ() - s2->as<ElevationStateSpace::StateType>()->getZ());
  const double len = std::max(space_->se2Distance(s1, s2), dz);
  return std::max(1u, static_cast<unsigned int>(std::ceil(len / resolution_)));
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
    if (dz > max_dz_ || !si_->isValid(cur)) {
      ok = false;
      break;
    }
    std::swap(prev, cur);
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
