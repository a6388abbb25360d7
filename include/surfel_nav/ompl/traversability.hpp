// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/ompl/robot_model.hpp"

namespace surfel_nav {

/// @brief A SurfelMap seen by one robot: which surfels it may drive on and what each costs, judged by the
/// robot's critic ranges and weights on the critics stored in the map (so one map serves several robots).
/// Immutable after construction except for the lazily computed regions (computed once, thread-safely):
/// every method may be called from many threads at once.
class Traversability {
public:
  /// @throws ParameterError if the robot is invalid or its d_e differs from the map's elevation.
  Traversability(std::shared_ptr<const SurfelMap> map, const RobotModel& robot);

  const SurfelMap& map() const { return *map_; }
  const std::shared_ptr<const SurfelMap>& mapPtr() const { return map_; }
  const RobotModel& robot() const { return robot_; }

  bool traversable(std::uint32_t i) const { return failed_[i] == 0; }
  /// CriticFlag bits that make surfel i non-traversable for this robot (0: traversable).
  std::uint8_t failed(std::uint32_t i) const { return failed_[i]; }
  /// J_i for this robot (eq. 6), M when non-traversable.
  float cost(std::uint32_t i) const { return cost_[i]; }
  double maxCost() const { return robot_.critics.max_cost; }
  const std::vector<std::uint32_t>& traversableIndices() const { return traversable_; }

  /// The surfel whose occupancy volume holds p (see SurfelMap::occupant).
  SurfacePoint occupant(const Eigen::Vector3d& p) const { return map_->occupant(p); }
  /// Cost at p: the occupying surfel's cost, M off the surface.
  double costAt(const Eigen::Vector3d& p) const;

  /// Connected region of each traversable surfel (-1 for non-traversable ones): neighbours within 1.5 d_s
  /// horizontally whose elevated layers differ by at most max_step + 1.5 d_s tan(max tilt).
  const std::vector<std::int32_t>& regions() const;
  /// Traversable surfels of region r, in map order.
  std::vector<std::uint32_t> regionMembers(std::int32_t r) const;

private:
  std::shared_ptr<const SurfelMap> map_;
  RobotModel robot_;
  std::vector<std::uint8_t> failed_;
  std::vector<float> cost_;
  std::vector<std::uint32_t> traversable_;
  mutable std::once_flag regions_once_;
  mutable std::vector<std::int32_t> regions_;
};

}  // namespace surfel_nav
