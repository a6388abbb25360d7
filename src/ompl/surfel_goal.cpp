// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/surfel_goal.hpp"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>

namespace ob = ompl::base;

namespace surfel_nav {
namespace {
constexpr unsigned int kGoalHeadings = 16;
}  // namespace

SurfelGoal::SurfelGoal(const ob::SpaceInformationPtr& si, const Eigen::Vector4d& goal, double tolerance_m,
                       double heading_tolerance_rad)
    : ob::GoalSampleableRegion(si), goal_(goal), heading_tolerance_(std::min(heading_tolerance_rad, M_PI)) {
  setThreshold(tolerance_m);
  const RobotModel& robot = si->getStateSpace()->as<ElevationStateSpace>()->traversability().robot();
  heading_weight_ = robot.motion_model == MotionModel::SE2 ? 0.5 : robot.turning_radius_m;
}

double SurfelGoal::positionGap(const ob::State* st) const {
  return (st->as<ElevationStateSpace::StateType>()->position() - goal_.head<3>()).norm();
}

double SurfelGoal::headingGap(const ob::State* st) const {
  return std::abs(std::remainder(st->as<ElevationStateSpace::StateType>()->getYaw() - goal_[3], 2.0 * M_PI));
}

bool SurfelGoal::isSatisfied(const ob::State* st) const { return isSatisfied(st, nullptr); }

bool SurfelGoal::isSatisfied(const ob::State* st, double* distance) const {
  if (distance) *distance = distanceGoal(st);
  return positionGap(st) <= threshold_ && headingGap(st) <= heading_tolerance_ + 1e-12;
}

double SurfelGoal::distanceGoal(const ob::State* st) const {
  return positionGap(st) + heading_weight_ * std::max(0.0, headingGap(st) - heading_tolerance_);
}

void SurfelGoal::sampleGoal(ob::State* st) const {
  auto* s = st->as<ElevationStateSpace::StateType>();
  for (int attempt = 0; attempt < 16; ++attempt) {
    double yaw = goal_[3];
    if (spreadsHeadings()) {
      std::lock_guard<std::mutex> lock(mutex_);
      yaw += rng_.uniformReal(-heading_tolerance_, heading_tolerance_);
    }
    s->setXYZYaw(goal_[0], goal_[1], goal_[2], yaw);
    if (si_->isValid(st)) return;  // a heading may put the body into an obstacle
  }
  s->setXYZYaw(goal_[0], goal_[1], goal_[2], goal_[3]);
}

unsigned int SurfelGoal::maxSampleCount() const { return spreadsHeadings() ? kGoalHeadings : 1; }

bool SurfelGoal::spreadsHeadings() const { return heading_tolerance_ > 0.0 && heading_tolerance_ < M_PI; }

}  // namespace surfel_nav
