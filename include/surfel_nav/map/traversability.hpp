// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief A SurfelMap seen by one robot: which surfels it may drive on and what each costs, judged by the
/// robot's critic ranges and weights on the critics stored in the map (so one map serves several robots).
/// Immutable after construction except for the lazily computed regions (computed once, thread-safely):
/// every method may be called from many threads at once.
class SURFEL_NAV_CORE_EXPORT Traversability {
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
  /// Integrated cost (cost x m) along the polyline point(0), ..., point(n - 1): the trapezoid rule of J on
  /// each segment. The library's one cost integral (SurfelCostObjective::motionCost, SurfelPlanner::pathCost).
  template <class PointAt>
  double costAlong(std::size_t n, PointAt&& point) const {
    if (n < 2) return 0.0;
    Eigen::Vector3d prev = point(std::size_t{0});
    double prev_cost = costAt(prev), total = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
      const Eigen::Vector3d p = point(k);
      const double c = costAt(p);
      total += 0.5 * (prev_cost + c) * (p - prev).norm();
      prev_cost = c;
      prev = p;
    }
    return total;
  }
  /// Whether the surfel whose volume holds p is traversable (false off the surface).
  bool traversableAt(const Eigen::Vector3d& p) const;
  /// The nearest point of a surface this robot may drive on within `tolerance_m` (SurfelMap::snap).
  SurfacePoint snap(const Eigen::Vector3d& p, double tolerance_m) const {
    return map_->snap(p, tolerance_m, [this](std::uint32_t i) { return traversable(i); });
  }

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
