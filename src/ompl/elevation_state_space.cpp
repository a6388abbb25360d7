// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/elevation_state_space.hpp"

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "ompl/dubins_space.hpp"
#include "ompl/se2_values.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/ompl/surfel_samplers.hpp"

namespace ob = ompl::base;

namespace surfel_nav {
namespace {

/// Projects a state on its (x, y): what KPIECE, SBL and ProjEST discretise.
class XYProjection : public ob::ProjectionEvaluator {
public:
  explicit XYProjection(const ob::StateSpace* space) : ob::ProjectionEvaluator(space) {}
  unsigned int getDimension() const override { return 2; }
  void defaultCellSizes() override {
    const auto* se2 = space_->as<ob::CompoundStateSpace>()->getSubspace(0)->as<ob::SE2StateSpace>();
    const ob::RealVectorBounds& b = se2->getBounds();
    cellSizes_ = {(b.high[0] - b.low[0]) / 20.0, (b.high[1] - b.low[1]) / 20.0};
  }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> out) const override {
    const auto* s = state->as<ElevationStateSpace::StateType>();
    out[0] = s->getX();
    out[1] = s->getY();
  }
};

/// A state of the space with its parts in one allocation, where OMPL allocates each part on its own (nine
/// allocations a state; a motion check allocates two states): the compound state, its component array, the
/// SE2 state with its components (the x, y values, the yaw), the z state and its value. Every motion model's
/// SE2 subspace (SE2, Dubins, Reeds-Shepp) has SE2StateSpace's state.
struct PackedState : ElevationStateSpace::StateType {
  ob::State* parts[2];
  ob::SE2StateSpace::StateType se2;
  ob::State* se2_parts[2];
  ob::RealVectorStateSpace::StateType xy;
  ob::SO2StateSpace::StateType yaw;
  ob::RealVectorStateSpace::StateType z;
  double xy_values[2];
  double z_value[1];
  PackedState() {
    components = parts;
    parts[0] = &se2;
    parts[1] = &z;
    se2.components = se2_parts;
    se2_parts[0] = &xy;
    se2_parts[1] = &yaw;
    xy.values = xy_values;
    z.values = z_value;
  }
};

}  // namespace

std::shared_ptr<ob::SE2StateSpace> makePlanarSpace(MotionModel model, double turning_radius_m) {
  if (model != MotionModel::SE2 && !(std::isfinite(turning_radius_m) && turning_radius_m > 0.0)) {
    std::ostringstream m;
    m << "the turning radius of a " << toString(model) << " space must be finite and > 0, got " << turning_radius_m;
    throw ParameterError(m.str());
  }
  switch (model) {
    case MotionModel::SE2: return std::make_shared<ob::SE2StateSpace>();
    case MotionModel::Dubins: return std::make_shared<detail::DubinsSpace>(turning_radius_m);
    case MotionModel::ReedsShepp: return std::make_shared<ob::ReedsSheppStateSpace>(turning_radius_m);
  }
  throw ParameterError("unknown motion model " + std::to_string(static_cast<int>(model)));
}

void ElevationStateSpace::StateType::setXYZYaw(double x, double y, double z, double yaw) {
  auto* se2 = as<ob::SE2StateSpace::StateType>(0);
  se2->setXY(x, y);
  // OMPL 1.5's SO2 bounds are [-pi, pi): normalise so that a heading of pi is in bounds.
  double a = std::remainder(yaw, 2.0 * M_PI);
  if (a >= M_PI) a -= 2.0 * M_PI;
  se2->setYaw(a);
  setZ(z);
}

ElevationStateSpace::ElevationStateSpace(std::shared_ptr<const Traversability> trav)
    : trav_(std::move(trav)), model_(MotionModel::SE2) {
  if (!trav_) throw ParameterError("ElevationStateSpace needs a Traversability");
  model_ = trav_->robot().motion_model;
  const SurfelMap& map = trav_->map();
  if (map.empty()) throw ParameterError("ElevationStateSpace needs a map with surfels; this one is empty");
  setName("Elevation" + getName());
  type_ = ob::STATE_SPACE_TYPE_COUNT + 17;
  dist_ = std::make_shared<const SurfelDistribution>(*trav_, /*cost_weighted=*/false, /*region=*/-1);

  const std::shared_ptr<ob::SE2StateSpace> se2 = makePlanarSpace(model_, trav_->robot().turning_radius_m);
  // Bounds: the elevated surfels' box, grown by one surfel reach so that surfel states never touch them.
  const Eigen::AlignedBox3d box = map.bounds();
  const double margin = map.params().surfaceReach();
  ob::RealVectorBounds xy(2);
  for (int k = 0; k < 2; ++k) {
    xy.low[k] = box.min()[k] - margin;
    xy.high[k] = box.max()[k] + margin;
  }
  se2->setBounds(xy);
  auto z = std::make_shared<ob::RealVectorStateSpace>(1);
  const double zmargin = map.params().volume_thickness_m + margin;
  z->setBounds(box.min().z() - zmargin, box.max().z() + zmargin);
  addSubspace(se2, 1.0);
  addSubspace(z, 1.0);
  lock();
  w_se2_ = getSubspaceWeight(0);
  w_z_ = getSubspaceWeight(1);
  w_xy_ = se2->getSubspaceWeight(0);
  w_yaw_ = se2->getSubspaceWeight(1);
  xy_bounds_ = &se2->getBounds();
  z_bounds_ = &z->getBounds();
}

double ElevationStateSpace::distance(const ob::State* a, const ob::State* b) const {
  if (model_ != MotionModel::SE2) return CompoundStateSpace::distance(a, b);
  // The same operations in the same order as CompoundStateSpace, SE2StateSpace, RealVectorStateSpace and
  // SO2StateSpace::distance: the same double, so planners stay deterministic with or without this.
  const auto* sa = a->as<StateType>()->as<ob::SE2StateSpace::StateType>(0);
  const auto* sb = b->as<StateType>()->as<ob::SE2StateSpace::StateType>(0);
  const double dx = sa->getX() - sb->getX(), dy = sa->getY() - sb->getY();
  double dyaw = std::fabs(sa->getYaw() - sb->getYaw());
  if (dyaw > M_PI) dyaw = 2.0 * M_PI - dyaw;
  double se2 = 0.0;
  se2 += w_xy_ * std::sqrt(dx * dx + dy * dy);
  se2 += w_yaw_ * dyaw;
  const double dz = a->as<StateType>()->getZ() - b->as<StateType>()->getZ();
  double d = 0.0;
  d += w_se2_ * se2;
  d += w_z_ * std::sqrt(dz * dz);
  return d;
}

ob::State* ElevationStateSpace::allocState() const { return new PackedState(); }

void ElevationStateSpace::freeState(ob::State* state) const {
  delete static_cast<PackedState*>(state->as<StateType>());
}

void ElevationStateSpace::copyState(ob::State* destination, const ob::State* source) const {
  // CompoundStateSpace::copyState's values (SE2's x, y and yaw, then z), without a virtual call per part.
  detail::setValues(destination, detail::valuesOf(source));
}

double ElevationStateSpace::se2Distance(const ob::State* a, const ob::State* b) const {
  return components_[0]->distance(a->as<StateType>()->components[0], b->as<StateType>()->components[0]);
}

void ElevationStateSpace::interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const {
  if (t <= 0.0) {
    if (state != from) copyState(state, from);
    return;
  }
  if (t >= 1.0) {
    if (state != to) copyState(state, to);
    return;
  }
  auto* out = state->as<StateType>();
  const double z_line = interpolatePlanar(from, to, t, state);
  out->setZ(trav_->followSurface(out->getX(), out->getY(), z_line));
}

double ElevationStateSpace::interpolatePlanar(const ob::State* from, const ob::State* to, double t,
                                              ob::State* state) const {
  // Read the ends first: `state` may alias `from` or `to`.
  const double z0 = from->as<StateType>()->getZ(), z1 = to->as<StateType>()->getZ();
  if (model_ != MotionModel::SE2) {
    components_[0]->interpolate(from->as<StateType>()->components[0], to->as<StateType>()->components[0], t,
                                state->as<StateType>()->components[0]);
    return z0 + t * (z1 - z0);
  }
  // The operations of OMPL 1.5's RealVectorStateSpace and SO2StateSpace::interpolate, in their order.
  const detail::StateValues a = detail::valuesOf(from), b = detail::valuesOf(to);
  detail::StateValues out;
  detail::interpolateSE2(a, b, t, out);
  auto* se2 = state->as<StateType>()->as<ob::SE2StateSpace::StateType>(0);
  se2->setXY(out.x, out.y);
  se2->setYaw(out.yaw);
  return z0 + t * (z1 - z0);
}

bool ElevationStateSpace::satisfiesBounds(const ob::State* state) const {
  if (model_ != MotionModel::SE2) return CompoundStateSpace::satisfiesBounds(state);
  const auto* s = state->as<StateType>();
  return withinBounds(s->getX(), s->getY(), s->getYaw(), s->getZ());
}

bool ElevationStateSpace::withinBounds(double x, double y, double yaw, double z) const {
  // RealVectorStateSpace's test (to within epsilon) for x, y and z, SO2StateSpace's for the yaw.
  const auto within = [](double v, double low, double high) {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    return !(v - eps > high || v + eps < low);
  };
  const ob::RealVectorBounds &xy = *xy_bounds_, &zb = *z_bounds_;
  return within(x, xy.low[0], xy.high[0]) && within(y, xy.low[1], xy.high[1]) && yaw < M_PI && yaw >= -M_PI &&
         within(z, zb.low[0], zb.high[0]);
}

void ElevationStateSpace::sanityChecks() const {
  const double zero = std::numeric_limits<double>::epsilon();
  const double eps = model_ == MotionModel::ReedsShepp ? 0.1 : std::numeric_limits<float>::epsilon();
  unsigned int flags = ~(ob::StateSpace::STATESPACE_INTERPOLATION | ob::StateSpace::STATESPACE_TRIANGLE_INEQUALITY |
                         ob::StateSpace::STATESPACE_DISTANCE_BOUND);
  if (model_ == MotionModel::Dubins) flags &= ~ob::StateSpace::STATESPACE_DISTANCE_SYMMETRIC;
  StateSpace::sanityChecks(zero, eps, flags);
}

ob::StateSamplerPtr ElevationStateSpace::allocDefaultStateSampler() const {
  if (!dist_->empty()) return std::make_shared<SurfelStateSampler>(this, dist_);
  return allocUniformStateSampler();
}

ob::StateSamplerPtr ElevationStateSpace::allocUniformStateSampler() const {
  return CompoundStateSpace::allocDefaultStateSampler();
}

void ElevationStateSpace::registerProjections() { registerDefaultProjection(std::make_shared<XYProjection>(this)); }

}  // namespace surfel_nav
