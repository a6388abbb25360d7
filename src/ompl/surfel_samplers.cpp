// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/surfel_samplers.hpp"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "surfel_nav/errors.hpp"

namespace ob = ompl::base;

namespace surfel_nav {

SurfelDistribution::SurfelDistribution(const Traversability& trav, bool cost_weighted, std::int32_t region)
    : trav_(&trav), region_(region) {
  auto members =
      std::make_shared<std::vector<std::uint32_t>>(region < 0 ? trav.traversableIndices() : trav.regionMembers(region));
  members_ = members;
  auto cdf = std::make_shared<std::vector<double>>();
  cdf_ = cdf;
  if (!cost_weighted || members->empty()) return;
  // Eq. 8: P(i) proportional to M / J_i; J is clamped at 1 so that zero-cost surfels stay finite.
  cdf->resize(members->size());
  double acc = 0.0;
  for (std::size_t k = 0; k < members->size(); ++k) {
    acc += trav.maxCost() / std::max(1.0, static_cast<double>(trav.cost((*members)[k])));
    (*cdf)[k] = acc;
  }
  for (double& c : *cdf) c /= acc;
}

std::shared_ptr<const SurfelDistribution> SurfelDistribution::withGuide(std::shared_ptr<const RouteGuide> guide,
                                                                        double fraction) const {
  auto out = std::make_shared<SurfelDistribution>(*this);
  const bool guided = guide && !guide->empty() && fraction > 0.0;
  out->guide_ = guided ? std::move(guide) : nullptr;
  out->guide_fraction_ = guided ? fraction : 0.0;
  return out;
}

std::uint32_t SurfelDistribution::draw(double u, double* heading) const {
  if (heading) *heading = std::numeric_limits<double>::quiet_NaN();
  if (u < guide_fraction_) return guide_->draw(u / guide_fraction_, heading);  // u / fraction: uniform in [0, 1)
  if (guide_fraction_ > 0.0) u = (u - guide_fraction_) / (1.0 - guide_fraction_);
  const std::vector<std::uint32_t>& members = *members_;
  const std::vector<double>& cdf = *cdf_;
  if (cdf.empty()) {
    const std::size_t k =
        std::min(members.size() - 1, static_cast<std::size_t>(u * static_cast<double>(members.size())));
    return members[k];
  }
  const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
  return members[std::min<std::size_t>(static_cast<std::size_t>(it - cdf.begin()), members.size() - 1)];
}

bool SurfelDistribution::allows(std::uint32_t i) const {
  if (!trav_->traversable(i)) return false;
  return region_ < 0 || trav_->regions()[i] == region_;
}

SurfelStateSampler::SurfelStateSampler(const ElevationStateSpace* space, std::shared_ptr<const SurfelDistribution> dist)
    : ob::StateSampler(space), space_(space), dist_(std::move(dist)) {}

void SurfelStateSampler::sampleUniform(ob::State* state) {
  // The paper's SVSS: an elevated traversable surfel (eq. 7) with a random heading.
  // A guide draw (RouteGuide) heads along the route: OMPL's SE2 metric counts heading differences, so tree
  // states along a corridor then stay nearer one another than to states behind its walls.
  double heading = 0.0;
  const std::uint32_t i = dist_->draw(rng_.uniform01(), &heading);
  const Eigen::Vector3d e = dist_->traversability().map().elevatedPosition(i);
  const double yaw = std::isfinite(heading) ? heading : rng_.uniformReal(-M_PI, M_PI);
  state->as<ElevationStateSpace::StateType>()->setXYZYaw(e.x(), e.y(), e.z(), yaw);
}

bool SurfelStateSampler::sampleAround(ob::State* state, const ob::State* near, double dx, double dy, double max_dz) {
  const auto* n = near->as<ElevationStateSpace::StateType>();
  const double x = n->getX() + dx, y = n->getY() + dy;
  const SurfelMap& map = dist_->traversability().map();
  const SurfacePoint sp = map.surfaceNear({x, y, n->getZ()}, std::max(max_dz, map.params().neighbor_radius_m));
  if (!sp) return false;
  const SurfacePoint occ = map.occupant(sp.position);
  if (!occ || !dist_->allows(occ.surfel)) return false;
  state->as<ElevationStateSpace::StateType>()->setXYZYaw(x, y, sp.position.z(), rng_.uniformReal(-M_PI, M_PI));
  return space_->satisfiesBounds(state);
}

void SurfelStateSampler::sampleUniformNear(ob::State* state, const ob::State* near, double distance) {
  for (int attempt = 0; attempt < 32; ++attempt) {
    const double r = distance * std::sqrt(rng_.uniform01()), a = rng_.uniformReal(-M_PI, M_PI);
    if (sampleAround(state, near, r * std::cos(a), r * std::sin(a), distance)) return;
  }
  space_->copyState(state, near);  // nothing traversable nearby: stay where we are
}

void SurfelStateSampler::sampleGaussian(ob::State* state, const ob::State* mean, double stddev) {
  for (int attempt = 0; attempt < 32; ++attempt)
    if (sampleAround(state, mean, rng_.gaussian(0.0, stddev), rng_.gaussian(0.0, stddev), 3.0 * stddev)) return;
  space_->copyState(state, mean);
}

SurfelValidStateSampler::SurfelValidStateSampler(const ob::SpaceInformation* si,
                                                 std::shared_ptr<const SurfelDistribution> dist)
    : ob::ValidStateSampler(si), sampler_(si->getStateSpace()->as<ElevationStateSpace>(), std::move(dist)) {
  name_ = "surfel";
}

void SurfelValidStateSampler::letWaitingThreadsIn() {
  // PRM's solution check waits for the graph lock once a millisecond: give it the lock that often.
  constexpr auto kEvery = std::chrono::milliseconds(1);
  if (std::chrono::steady_clock::now() - last_pause_ < kEvery) return;
  std::this_thread::sleep_for(std::chrono::microseconds(1));  // the kernel's timer slack makes it ~50 us
  last_pause_ = std::chrono::steady_clock::now();
}

bool SurfelValidStateSampler::sample(ob::State* state) {
  letWaitingThreadsIn();
  for (unsigned int k = 0; k < attempts_; ++k) {
    sampler_.sampleUniform(state);
    if (si_->isValid(state)) return true;  // e.g. the body check may still refuse a traversable surfel
  }
  return false;
}

bool SurfelValidStateSampler::sampleNear(ob::State* state, const ob::State* near, double distance) {
  letWaitingThreadsIn();
  for (unsigned int k = 0; k < attempts_; ++k) {
    sampler_.sampleUniformNear(state, near, distance);
    if (si_->isValid(state) && si_->distance(state, near) > 0.0) return true;
  }
  return false;
}

ob::ValidStateSamplerAllocator surfelValidStateSamplerAllocator(const ElevationStateSpace& space) {
  return surfelValidStateSamplerAllocator(space.surfelDistribution());
}

ob::ValidStateSamplerAllocator surfelValidStateSamplerAllocator(std::shared_ptr<const SurfelDistribution> dist) {
  return [dist](const ob::SpaceInformation* si) -> ob::ValidStateSamplerPtr {
    return std::make_shared<SurfelValidStateSampler>(si, dist);
  };
}

ob::StateSamplerAllocator surfelStateSamplerAllocator(std::shared_ptr<const SurfelDistribution> dist) {
  return [dist](const ob::StateSpace* space) -> ob::StateSamplerPtr {
    const auto* es = space->as<ElevationStateSpace>();
    if (dist->empty()) return es->allocUniformStateSampler();
    return std::make_shared<SurfelStateSampler>(es, dist);
  };
}

ob::StateSamplerAllocator uniformStateSamplerAllocator() {
  return [](const ob::StateSpace* space) { return space->as<ElevationStateSpace>()->allocUniformStateSampler(); };
}

}  // namespace surfel_nav
