// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief Why a state is invalid.
enum class InvalidReason : std::uint8_t {
  None,            ///< valid
  OutOfBounds,     ///< outside the space's bounds
  OffSurface,      ///< not inside the occupancy volume of any surfel
  NonTraversable,  ///< on a surfel whose critics leave the robot's ranges (see `failed_critics`)
  BodyCollision,   ///< the robot's body box holds a point of the cloud (a low ceiling, an overhang)
};

/// @brief A state's validity, with the reason when it is invalid.
struct SURFEL_NAV_CORE_EXPORT Validity {
  InvalidReason reason = InvalidReason::None;
  std::uint8_t failed_critics = 0;  ///< CriticFlag bits, for NonTraversable
  std::uint32_t surfel = SurfacePoint::kNone;
  explicit operator bool() const { return reason == InvalidReason::None; }
  /// One line, e.g. "non-traversable surfel (tilt, ground clearance)".
  std::string describe() const;
};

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

  bool traversable(std::uint32_t i) const { return (traversable_bits_[i >> 6] >> (i & 63)) & 1u; }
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

  /// @name The motion rule (SurfelValidityChecker, SurfelMotionValidator and regions() all use it)
  /// @{
  /// A state at p (on an elevated layer) with heading `yaw`, bounds aside: inside the occupancy volume of a
  /// surfel this robot may drive on and, with RobotModel::check_body, its body box (footprint x [ground
  /// clearance, height] on that surfel, axes along the heading and the normal) holds no cloud point.
  Validity stateValidity(const Eigen::Vector3d& p, double yaw) const;
  /// The z of a terrain-following state at (x, y) whose straight-line z would be `z_line`: the elevated layer
  /// there nearest z_line (SurfelMap::surfaceNear), z_line itself off the surface.
  double followSurface(double x, double y, double z_line) const;
  /// Both at once, from one walk of the map (SurfelMap::occupantOnSurface): `z` = followSurface(x, y, z_line),
  /// and the result is stateValidity({x, y, z}, yaw), bit for bit (SurfelMotionValidator's per-state work).
  Validity followedStateValidity(double x, double y, double z_line, double yaw, double& z) const;
  /// Largest rise or drop between consecutive checked states of a motion: a step plus the slope the robot may
  /// climb over one check, max_step + motion_resolution tan(max tilt).
  double maxStepBetweenChecks() const { return max_step_between_checks_; }
  /// Number of checked states of a motion of planar length `planar_m` and height change `dz_m`:
  /// ceil(max(planar, |dz|) / motion_resolution), at least 1.
  unsigned int motionSteps(double planar_m, double dz_m) const;
  /// @}

  /// Connected region of each traversable surfel (-1 for non-traversable ones), by the motion rule: surfels i
  /// and j are joined where a motion can pass from i's occupancy volume to j's between two checked states,
  /// i.e. their centres are within footprint(i) + footprint(j) + motion_resolution horizontally (a volume's
  /// horizontal reach: surfaceReach() plus half its thickness times sin(tilt)), and there their layers are
  /// within maxStepBetweenChecks() in z. So a motion the validator accepts does not leave its region
  /// (tests/test_regions.cpp grows trees on every scene), and a step it refuses splits a region. The body check
  /// is left out: a passage only the body closes stays joined (planning then ends approximate). Computed once.
  const std::vector<std::int32_t>& regions() const;
  /// The regions a state at p (on an elevated layer) drives into: its occupant's, and those of the surfels a
  /// motion from p can pass to by regions()' rule; sorted, unique; empty off traversable ground.
  std::vector<std::int32_t> regionsAt(const Eigen::Vector3d& p) const;
  /// The shortest chain of surfels (3-D length between elevated centres, A*) from surfel `from` to surfel `to`
  /// along the joins of regions(), both ends included; empty when none joins them or either is not traversable.
  /// A join that leaves a seam between the layers (not one of corridor()'s sure joins) counts 20 m longer, so
  /// the chain goes round such a seam where it can. A guide for sampling (SurfelPlanner), not a path: it
  /// ignores headings and the body.
  std::vector<std::uint32_t> route(std::uint32_t from, std::uint32_t to) const;
  /// The traversable surfels within `radius_m` of a chain of surfels (e.g. route()) along sure joins: joined
  /// pairs whose layers meet without a seam, so every motion between their centres passes (a join of regions()
  /// may leave a seam up to one check wide). Sorted by index. A neighbouring strip of a lidar scan that no
  /// motion reaches from the chain here stays out, however near it lies.
  std::vector<std::uint32_t> corridor(const std::vector<std::uint32_t>& chain, double radius_m) const;
  /// Traversable surfels of region r, in map order.
  std::vector<std::uint32_t> regionMembers(std::int32_t r) const;

private:
  /// stateValidity's judgement of a state whose occupant is `occ` (the occupant query done).
  Validity judge(const SurfacePoint& occ, double yaw) const;
  /// Calls f(j) for each traversable j != i that regions() joins to i; `skip(j)` before the layer test.
  template <class Skip, class F>
  void forEachJoined(std::uint32_t i, Skip&& skip, F&& f) const;
  bool transitionAllowed(std::uint32_t i, std::uint32_t j, const Eigen::Vector3f& at) const;
  /// A join of regions() whose layers meet without a seam (see corridor()).
  bool surelyJoined(std::uint32_t i, std::uint32_t j) const;

  std::shared_ptr<const SurfelMap> map_;
  RobotModel robot_;
  std::vector<std::uint8_t> failed_;
  /// Bit i: surfel i is traversable (failed_[i] == 0), read by every state check. Surfel indices do not follow
  /// space, so the states of one motion read entries far apart: a bit a surfel (38 KB for 305 k surfels) stays
  /// in the caches where a byte a surfel missed them.
  std::vector<std::uint64_t> traversable_bits_;
  std::vector<float> cost_;
  std::vector<float> footprint_;  ///< per surfel: its occupancy volume's horizontal reach (regions())
  std::vector<std::uint32_t> traversable_;
  double max_step_between_checks_ = 0.0;
  float join_window_ = 0.f, join_dz_ = 0.f;  ///< regions()' neighbour search: horizontal radius, z window
  mutable std::once_flag regions_once_;
  mutable std::vector<std::int32_t> regions_;
};

}  // namespace surfel_nav
