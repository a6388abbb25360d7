// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/surfel_cost_objective.hpp"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>

#include <cmath>

#include "surfel_nav/errors.hpp"

namespace ob = ompl::base;

namespace surfel_nav {
namespace {

/// OMPL's path length, with rejection-based informed sampling: OMPL's direct informed sampler supports only
/// RealVector, SE2 and SE3 spaces, so InformedRRT* and BIT* would throw on the elevation space. Rejection
/// sampling draws from the space's (surfel) sampler and keeps states that could improve the solution.
class ElevationPathLength : public ob::PathLengthOptimizationObjective {
public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(pdef, max_calls);
  }
};

}  // namespace

SurfelCostObjective::SurfelCostObjective(const ob::SpaceInformationPtr& si)
    : ob::StateCostIntegralObjective(si, true),
      space_(dynamic_cast<const ElevationStateSpace*>(si->getStateSpace().get())) {
  if (!space_) throw ParameterError("SurfelCostObjective needs an ElevationStateSpace");
  resolution_ = space_->traversability().robot().motion_resolution_m;
  description_ = "Surfel cost (SCOO)";
}

ob::Cost SurfelCostObjective::stateCost(const ob::State* s) const {
  return ob::Cost(space_->traversability().costAt(s->as<ElevationStateSpace::StateType>()->position()));
}

ob::Cost SurfelCostObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  // Trapezoid rule of J along the terrain-following motion, in steps of at most resolution_ (SE2 length).
  const auto* a = s1->as<ElevationStateSpace::StateType>();
  const auto* b = s2->as<ElevationStateSpace::StateType>();
  const double len = std::max(space_->se2Distance(s1, s2), std::abs(a->getZ() - b->getZ()));
  const unsigned int n = std::max(1u, static_cast<unsigned int>(std::ceil(len / resolution_)));
  ob::State* cur = si_->allocState();
  const double total = space_->traversability().costAlong(n + 1, [&](std::size_t k) -> Eigen::Vector3d {
    if (k == 0) return a->position();
    space_->interpolate(s1, s2, static_cast<double>(k) / n, cur);
    return cur->as<ElevationStateSpace::StateType>()->position();
  });
  si_->freeState(cur);
  return ob::Cost(total);
}

std::string toString(ObjectiveKind k) {
  switch (k) {
    case ObjectiveKind::Length: return "length";
    case ObjectiveKind::Cost: return "cost";
    case ObjectiveKind::Combined: return "combined";
  }
  return "?";
}

ObjectiveKind parseObjective(const std::string& name) {
  if (name == "length") return ObjectiveKind::Length;
  if (name == "cost") return ObjectiveKind::Cost;
  if (name == "combined") return ObjectiveKind::Combined;
  throw ParameterError("unknown objective '" + name + "'; known objectives: length, cost, combined");
}

ob::OptimizationObjectivePtr makeObjective(const ob::SpaceInformationPtr& si, ObjectiveKind kind, double cost_weight) {
  if (!std::isfinite(cost_weight) || cost_weight < 0.0)
    throw ParameterError("cost_weight must be finite and >= 0, got " + std::to_string(cost_weight));
  const ob::OptimizationObjectivePtr length = std::make_shared<ElevationPathLength>(si);
  switch (kind) {
    case ObjectiveKind::Length: return length;
    case ObjectiveKind::Cost: return std::make_shared<SurfelCostObjective>(si);
    case ObjectiveKind::Combined: {
      const ob::OptimizationObjectivePtr scoo = std::make_shared<SurfelCostObjective>(si);
      return length + cost_weight * scoo;  // OMPL's MultiOptimizationObjective
    }
  }
  return length;
}

}  // namespace surfel_nav
