// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <ompl/base/StateSampler.h>
#include <ompl/base/ValidStateSampler.h>

#include <chrono>
#include <memory>
#include <vector>

#include "surfel_nav/ompl/elevation_state_space.hpp"
#include "surfel_nav/ompl/export.hpp"
#include "surfel_nav/ompl/route_guide.hpp"

namespace surfel_nav {

/// @brief The index distribution over traversable surfels shared by both samplers: uniform, or weighted
/// by M / max(J_i, 1) (paper eq. 8; J is clamped at 1 so that zero-cost surfels get a finite weight),
/// optionally restricted to one connected region. Immutable; shared by all sampler instances, and a guided copy
/// (withGuide) shares its members and weights.
class SURFEL_NAV_OMPL_EXPORT SurfelDistribution {
public:
  SurfelDistribution(const Traversability& trav, bool cost_weighted, std::int32_t region);
  /// This distribution with a fraction `fraction` of its draws made by `guide` (the window of a tube around a
  /// route to the goal that follows the tree: RouteGuide), each heading along the route; unguided when `guide`
  /// is null or empty.
  std::shared_ptr<const SurfelDistribution> withGuide(std::shared_ptr<const RouteGuide> guide, double fraction) const;
  /// The guide drawing a fraction of the samples (null when unguided).
  const std::shared_ptr<const RouteGuide>& guide() const { return guide_; }
  bool empty() const { return members_->empty(); }
  std::size_t size() const { return members_->size(); }
  /// Draws a surfel index from u in [0, 1); `heading` (optional) is set to the route's heading of a guide draw,
  /// NaN otherwise.
  std::uint32_t draw(double u, double* heading = nullptr) const;
  const std::vector<std::uint32_t>& members() const { return *members_; }
  /// Whether surfel i may be sampled (traversable, and in the region when restricted).
  bool allows(std::uint32_t i) const;
  const Traversability& traversability() const { return *trav_; }

private:
  const Traversability* trav_;
  std::int32_t region_;
  std::shared_ptr<const std::vector<std::uint32_t>> members_;
  std::shared_ptr<const std::vector<double>> cdf_;  // empty for the uniform distribution
  std::shared_ptr<const RouteGuide> guide_;
  double guide_fraction_ = 0.0;
};

/// @brief StateSampler on the elevated traversable surfels with a uniform random heading (used by RRT*,
/// BIT*, FMT*, LazyPRM*, ... which draw from the space's sampler). One instance per thread, as in OMPL.
class SURFEL_NAV_OMPL_EXPORT SurfelStateSampler : public ompl::base::StateSampler {
public:
  SurfelStateSampler(const ElevationStateSpace* space, std::shared_ptr<const SurfelDistribution> dist);
  void sampleUniform(ompl::base::State* state) override;
  /// A traversable surfel state within `distance` (horizontal) of `near`, on the layer nearest to it.
  void sampleUniformNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;
  void sampleGaussian(ompl::base::State* state, const ompl::base::State* mean, double stddev) override;

private:
  bool sampleAround(ompl::base::State* state, const ompl::base::State* near, double dx, double dy, double max_dz);
  const ElevationStateSpace* space_;
  std::shared_ptr<const SurfelDistribution> dist_;
};

/// @brief The paper's SVSS: a ValidStateSampler drawing only states on traversable elevated surfels
/// (then checked by the space information's validity checker, e.g. for the robot body), with a random
/// heading. Used by the PRM family. One instance per thread.
///
/// At most once per millisecond a sample ends with a short sleep of the calling thread: OMPL 1.5.2's PRM checks
/// for a solution from a second thread every millisecond, under the graph lock its roadmap thread holds while
/// it connects each new milestone and takes again at once when the next sample is instant, as these are;
/// without the pause the check starved until the growth phase ended (0.2-0.4 s), however early start and goal
/// were joined (issue 13). The samples drawn are the same.
class SURFEL_NAV_OMPL_EXPORT SurfelValidStateSampler : public ompl::base::ValidStateSampler {
public:
  SurfelValidStateSampler(const ompl::base::SpaceInformation* si, std::shared_ptr<const SurfelDistribution> dist);
  bool sample(ompl::base::State* state) override;
  bool sampleNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;

private:
  /// The sleep above, if a millisecond has passed since the last one.
  void letWaitingThreadsIn();
  SurfelStateSampler sampler_;
  std::chrono::steady_clock::time_point last_pause_{};
};

/// @brief Allocator for SpaceInformation::setValidStateSamplerAllocator(); each allocation uses the space's
/// sampling settings (cost weighting, region) at that time. `space` must outlive the allocator.
/// @brief The PRM family's valid-state sampler over the space's default distribution (every traversable
/// surfel): for SpaceInformation::setValidStateSamplerAllocator.
SURFEL_NAV_OMPL_EXPORT ompl::base::ValidStateSamplerAllocator surfelValidStateSamplerAllocator(
    const ElevationStateSpace& space);
/// @brief Same, drawing from `dist` (a region, cost weighting).
SURFEL_NAV_OMPL_EXPORT ompl::base::ValidStateSamplerAllocator surfelValidStateSamplerAllocator(
    std::shared_ptr<const SurfelDistribution> dist);

/// @brief The sampling of one problem, for ElevationStateSpace::setStateSamplerAllocator (OMPL's per-problem
/// switch; RRT*, BIT*, FMT* and most planners draw from the space's StateSampler): SurfelStateSamplers
/// drawing from `dist` (OMPL's uniform sampler when `dist` is empty).
SURFEL_NAV_OMPL_EXPORT ompl::base::StateSamplerAllocator surfelStateSamplerAllocator(
    std::shared_ptr<const SurfelDistribution> dist);
/// @brief OMPL's uniform sampling of the space's bounds (ElevationStateSpace::allocUniformStateSampler).
SURFEL_NAV_OMPL_EXPORT ompl::base::StateSamplerAllocator uniformStateSamplerAllocator();

}  // namespace surfel_nav
