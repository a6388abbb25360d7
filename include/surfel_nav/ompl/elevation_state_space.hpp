// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <Eigen/Core>
#include <memory>
#include <utility>

#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/map/traversability.hpp"
#include "surfel_nav/ompl/export.hpp"

namespace surfel_nav {

class SurfelDistribution;

/// @brief The planar (x, y, yaw) space of a motion model, without bounds: OMPL's SE2StateSpace, a Dubins
/// space of turning radius `turning_radius_m` (surfel_nav's own curves, because OMPL 1.5.2's
/// DubinsStateSpace can abort the process on an internal assertion), or OMPL's ReedsSheppStateSpace.
/// ElevationStateSpace composes it with z; a planner on another map (a 2-D grid, say) gets the same curves.
/// @throws ParameterError when a Dubins or Reeds-Shepp radius is not finite and > 0.
SURFEL_NAV_OMPL_EXPORT std::shared_ptr<ompl::base::SE2StateSpace> makePlanarSpace(MotionModel model,
                                                                                  double turning_radius_m);

/// @brief The paper's elevation state space: SE2 (plain, Dubins or Reeds-Shepp) composed with z
/// (Sec. III-B). Bounds come from the map. Interpolation follows the terrain: the SE2 part is interpolated
/// by the SE2 model and z is put on the elevated surfel layer under the interpolated x, y (the layer
/// nearest the straight-line z), so intermediate states lie on the surface; t = 0 and t = 1 return the end
/// points exactly. Distance is the SE2 model's distance plus |dz| (OMPL's compound distance, weights 1, 1).
///
/// Thread safety: every const method is safe to call concurrently (no mutable scratch state); the
/// samplers it allocates are per-thread objects as OMPL expects.
class SURFEL_NAV_OMPL_EXPORT ElevationStateSpace : public ompl::base::CompoundStateSpace {
public:
  class StateType : public ompl::base::CompoundStateSpace::StateType {
  public:
    double getX() const { return as<ompl::base::SE2StateSpace::StateType>(0)->getX(); }
    double getY() const { return as<ompl::base::SE2StateSpace::StateType>(0)->getY(); }
    double getYaw() const { return as<ompl::base::SE2StateSpace::StateType>(0)->getYaw(); }
    double getZ() const { return as<ompl::base::RealVectorStateSpace::StateType>(1)->values[0]; }
    void setZ(double z) { as<ompl::base::RealVectorStateSpace::StateType>(1)->values[0] = z; }
    Eigen::Vector3d position() const { return {getX(), getY(), getZ()}; }
    /// Sets the state; yaw is normalised to [-pi, pi) (OMPL 1.5's SO2 bounds).
    void setXYZYaw(double x, double y, double z, double yaw);
  };

  /// @param traversability the map as this robot sees it (also used by the surfel state sampler).
  explicit ElevationStateSpace(std::shared_ptr<const Traversability> traversability);

  MotionModel motionModel() const { return model_; }
  const Traversability& traversability() const { return *trav_; }
  const std::shared_ptr<const Traversability>& traversabilityPtr() const { return trav_; }

  /// Length of the SE2 part of the motion (Dubins / Reeds-Shepp curve length, or straight line) [m].
  double se2Distance(const ompl::base::State* a, const ompl::base::State* b) const;

  /// OMPL's compound distance, w_se2 (w_xy |dxy| + w_yaw |dyaw|) + w_z |dz|, bit for bit; for the SE2 model
  /// computed directly from the state's components instead of through three levels of virtual calls (the
  /// planners' nearest-neighbour searches spend most of their time here). Dubins and Reeds-Shepp: OMPL's.
  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;

  /// OMPL's compound bounds test (x, y within the bounds and z within its bounds, both to within machine epsilon;
  /// yaw in [-pi, pi)), the same answer; for the SE2 model read from the state directly (every checked state of a
  /// motion asks). Dubins and Reeds-Shepp: OMPL's.
  bool satisfiesBounds(const ompl::base::State* state) const override;
  /// The same test for the SE2 model on a state's values (x, y, yaw, z).
  bool withinBounds(double x, double y, double yaw, double z) const;

  /// As the SE2 model's: Dubins is neither a metric nor symmetric (OMPL then avoids GNAT, which can loop
  /// forever on a non-metric distance).
  bool isMetricSpace() const override { return components_[0]->isMetricSpace(); }
  bool hasSymmetricDistance() const override { return components_[0]->hasSymmetricDistance(); }
  bool hasSymmetricInterpolate() const override { return components_[0]->hasSymmetricInterpolate(); }

  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  /// interpolate()'s first half for 0 < t < 1: the SE2 part of `state` by the motion model (for SE2 the same
  /// doubles as OMPL's SE2StateSpace::interpolate, computed directly); returns the straight-line z, which
  /// interpolate() then puts on the surface (Traversability::followSurface).
  double interpolatePlanar(const ompl::base::State* from, const ompl::base::State* to, double t,
                           ompl::base::State* state) const;

  /// OMPL's own checks with the flags OMPL uses for its Dubins space (interpolation, triangle inequality
  /// and distance bound off, symmetry off for Dubins): terrain-following interpolation is not a geodesic of
  /// the compound metric, exactly as a Dubins curve is not.
  void sanityChecks() const override;

  /// The surfel StateSampler over surfelDistribution(): elevated traversable surfels, uniformly, with a
  /// random heading (OMPL's uniform sampling when no surfel is traversable). Another sampling for one
  /// problem is OMPL's setStateSamplerAllocator() with surfelStateSamplerAllocator(distribution) (a region,
  /// cost weighting) or uniformStateSamplerAllocator() (surfel_samplers.hpp); the space itself never changes.
  ompl::base::StateSamplerPtr allocDefaultStateSampler() const override;
  /// OMPL's uniform sampler of the compound space over the bounds (the comparison the paper makes).
  ompl::base::StateSamplerPtr allocUniformStateSampler() const;

  /// Default projection: (x, y), cells of 1/20 of the map's extent (KPIECE, SBL, ProjEST, ...).
  void registerProjections() override;

  /// A state and its parts (SE2's x, y and yaw, z) in one allocation; freeState() frees it whole, and
  /// copyState() copies the four values. The parts are OMPL's state types, reached as OMPL reaches them
  /// (`components`), but no part may be freed on its own.
  ompl::base::State* allocState() const override;
  void freeState(ompl::base::State* state) const override;
  void copyState(ompl::base::State* destination, const ompl::base::State* source) const override;

  /// The default sampler's distribution: every traversable surfel, uniformly (built with the space).
  const std::shared_ptr<const SurfelDistribution>& surfelDistribution() const { return dist_; }

private:
  std::shared_ptr<const Traversability> trav_;
  MotionModel model_;
  std::shared_ptr<const SurfelDistribution> dist_;
  // Subspace weights of the compound distance, read once (the space is locked): se2, z; the SE2 part's xy, yaw.
  double w_se2_ = 1.0, w_z_ = 1.0, w_xy_ = 1.0, w_yaw_ = 0.5;
  // The subspaces' bounds objects (setBounds() assigns to them; they live as long as the space).
  const ompl::base::RealVectorBounds* xy_bounds_ = nullptr;
  const ompl::base::RealVectorBounds* z_bounds_ = nullptr;
};

}  // namespace surfel_nav
