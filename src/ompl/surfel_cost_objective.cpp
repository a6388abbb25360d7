// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/surfel_cost_objective.hpp"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>

#include <cmath>

#include "surfel_nav/errors.hpp"

namespace ob = ompl::base;

namespace surfel_nav {
namespace {

/// Rejection sampling of states whose heuristic solution cost through them is under the bound, drawn from the
/// problem's sampler (problemInformedSampler).
///
/// The lower bound of the (min, max) form is not applied. BIT* asks each batch for [its lower bound on any
/// solution, max), that bound being the space's distance from the start to a goal state (xy + |dz| + heading
/// term), while the heuristic here is OMPL's: the distance from the start plus the objective's cost to go, the
/// goal region's 3-D gap. Between start and goal that sum falls below BIT*'s bound, so honouring it rejected
/// exactly the samples BIT* needs: on the spiral every sample of the ramp under the goal (BIT* stopped at the
/// first turn, 0 of 5 problems). Ignoring it only over-samples the inner part of the informed set when BIT*
/// samples in slices (use_just_in_time_sampling).
class ProblemRejectionSampler : public ob::InformedSampler {
public:
  ProblemRejectionSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls)
      : ob::InformedSampler(pdef, max_calls), base_(space_->allocStateSampler()) {}
  bool sampleUniform(ob::State* state, const ob::Cost& max_cost) override { return sampleUnder(state, max_cost); }
  bool sampleUniform(ob::State* state, const ob::Cost& /*min_cost*/, const ob::Cost& max_cost) override {
    return sampleUnder(state, max_cost);
  }
  bool hasInformedMeasure() const override { return false; }
  double getInformedMeasure(const ob::Cost&) const override { return space_->getMeasure(); }
  double getInformedMeasure(const ob::Cost&, const ob::Cost&) const override { return space_->getMeasure(); }

private:
  /// f(state) < max_cost, in at most numIters_ draws.
  bool sampleUnder(ob::State* state, const ob::Cost& max_cost) {
    for (unsigned int k = 0; k < numIters_; ++k) {
      base_->sampleUniform(state);
      if (opt_->isCostBetterThan(heuristicSolnCost(state), max_cost)) return true;
    }
    return false;
  }
  ob::StateSamplerPtr base_;
};

/// OMPL's path length, with informed sampling from the problem's sampler: OMPL's direct informed sampler
/// supports only RealVector, SE2 and SE3 spaces, so InformedRRT* and BIT* would throw on the elevation space.
class ElevationPathLength : public ob::PathLengthOptimizationObjective {
public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return problemInformedSampler(pdef, max_calls);
  }
};

/// length + w SCOO (OMPL's operators build the same MultiOptimizationObjective), with the same informed sampling.
class ElevationCombined : public ob::MultiOptimizationObjective {
public:
  ElevationCombined(const ob::SpaceInformationPtr& si, const ob::OptimizationObjectivePtr& length,
                    const ob::OptimizationObjectivePtr& scoo, double weight)
      : ob::MultiOptimizationObjective(si) {
    addObjective(length, 1.0);
    addObjective(scoo, weight);
    lock();
  }
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return problemInformedSampler(pdef, max_calls);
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

ob::InformedSamplerPtr problemInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls) {
  return std::make_shared<ProblemRejectionSampler>(pdef, max_calls);
}

ob::InformedSamplerPtr SurfelCostObjective::allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                                      unsigned int max_calls) const {
  return problemInformedSampler(pdef, max_calls);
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
      return std::make_shared<ElevationCombined>(si, length, scoo, cost_weight);
    }
  }
  return length;
}

}  // namespace surfel_nav
