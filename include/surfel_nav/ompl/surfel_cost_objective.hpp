// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <ompl/base/objectives/StateCostIntegralObjective.h>

#include <string>

#include "surfel_nav/ompl/elevation_state_space.hpp"
#include "surfel_nav/ompl/export.hpp"

namespace surfel_nav {

/// @brief The paper's SCOO: a state-cost integral whose state cost is the surfel cost J at the state
/// (eq. 6; M off the surface) and whose motion cost integrates J over the terrain-following motion by the
/// trapezoid rule every `motion_resolution_m` metres of 3-D arc length: units cost x metres. Composes with
/// OMPL's objectives (`+`, `*`, MultiOptimizationObjective). Thread-safe.
class SURFEL_NAV_OMPL_EXPORT SurfelCostObjective : public ompl::base::StateCostIntegralObjective {
public:
  explicit SurfelCostObjective(const ompl::base::SpaceInformationPtr& si);
  ompl::base::Cost stateCost(const ompl::base::State* s) const override;
  ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  /// Rejection sampling from the problem's sampler (see problemInformedSampler).
  ompl::base::InformedSamplerPtr allocInformedStateSampler(const ompl::base::ProblemDefinitionPtr& pdef,
                                                           unsigned int max_calls) const override;

private:
  const ElevationStateSpace* space_;
  double resolution_;
};

/// @brief Which objective a plan optimises.
enum class ObjectiveKind : std::uint8_t {
  Length,    ///< OMPL's path length (in the space's distance), with rejection informed sampling.
  Cost,      ///< SurfelCostObjective alone.
  Combined,  ///< length + cost_weight * SCOO, through OMPL's operators (paper Sec. III-C).
};
SURFEL_NAV_OMPL_EXPORT std::string toString(ObjectiveKind k);
SURFEL_NAV_OMPL_EXPORT ObjectiveKind parseObjective(const std::string& name);  ///< "length", "cost", "combined"

/// @brief Informed sampling (BIT*, Informed RRT*) by rejection, drawing from the problem's sampler: the space's
/// allocStateSampler(), which follows setStateSamplerAllocator (SurfelPlanner: uniform, a region, a route
/// guide). OMPL 1.5's RejectionInfSampler draws from allocDefaultStateSampler() instead, so these planners would
/// sample every traversable surfel whatever the problem chose. Every objective of makeObjective uses it.
SURFEL_NAV_OMPL_EXPORT ompl::base::InformedSamplerPtr problemInformedSampler(
    const ompl::base::ProblemDefinitionPtr& pdef, unsigned int max_calls);

/// @brief Allocates the objective; `cost_weight` scales SCOO in the combined objective (per cost unit).
SURFEL_NAV_OMPL_EXPORT ompl::base::OptimizationObjectivePtr makeObjective(const ompl::base::SpaceInformationPtr& si,
                                                                          ObjectiveKind kind,
                                                                          double cost_weight = 1.0 / 255.0);

}  // namespace surfel_nav
