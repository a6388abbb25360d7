// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <ompl/geometric/SimpleSetup.h>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/parameters.hpp"
#include "surfel_nav/ompl/elevation_state_space.hpp"
#include "surfel_nav/ompl/surfel_cost_objective.hpp"
#include "surfel_nav/ompl/surfel_goal.hpp"
#include "surfel_nav/ompl/surfel_samplers.hpp"
#include "surfel_nav/ompl/surfel_validity.hpp"
#include "surfel_nav/ompl/export.hpp"

namespace surfel_nav {

/// @brief How a plan is set up. Accepted values and meanings: plannerParameterTable() (key "planner.<member>").
struct PlannerOptions {
  /// OMPL geometric planner by name (case-insensitive, '*' or "star"): PRM, PRMstar, LazyPRM, LazyPRMstar,
  /// RRT, RRTConnect, RRTstar, InformedRRTstar, BITstar, FMT, KPIECE1, BKPIECE1, LBKPIECE1, SBL, EST,
  /// ProjEST, SST, TRRT, AnytimePathShortening (RRTConnect + PRM* in parallel threads).
  std::string planner = "RRTConnect";
  ObjectiveKind objective = ObjectiveKind::Length;
  double cost_weight = 4.0 / 255.0;  ///< SCOO weight in ObjectiveKind::Combined
  double time_s = 5.0;               ///< planning time budget [s]
  bool surfel_sampling = true;       ///< false: OMPL's default uniform sampling (for comparisons)
  bool cost_weighted_sampling = false;
  bool restrict_to_start_region = true;  ///< sample only the connected region of the start and the goal
  /// Start and goal in different connected regions (Traversability::regions): answered at once, unplanned.
  bool refuse_unreachable = true;
  /// Fraction of the surfel samples drawn from a tube around the shortest route of surfels from the start to the
  /// goal (Traversability::route), heading along it, in a window just past the tree's progress (RouteGuide), for
  /// the planners that grow one tree from the start (RRT, RRTstar, InformedRRTstar, TRRT, BITstar): goals at
  /// dead ends, behind narrow openings, along strips, up spiral ramps (0: none).
  double guide_sampling_fraction = 0.3;
  double guide_radius_m = 1.0;  ///< the tube's radius around the route, along its sure joins (Traversability::corridor)
  double guide_window_m = 4.0;  ///< how far past the tree's progress along the route the guide draws
  /// Longest motion a tree planner adds at once (OMPL's `range`) [m]. 0: automatic, for the RRT family (RRT,
  /// RRTConnect, RRTstar, InformedRRTstar, TRRT, ...) 20 d_s (4 m at the published 0.2 m) or OMPL's fifth of
  /// the space's extent where that is shorter; the other planners keep OMPL's choice.
  double range_m = 0.0;
  double snap_tolerance_m = 1.0;  ///< start/goal must be within this of a traversable surface
  double goal_tolerance_m = 0.2;  ///< exact solution: goal gap under this (the paper's 0.2 m)
  /// ... and heading within +- this of the goal's [deg]; 180: any heading (the paper's goal).
  double goal_heading_tolerance_deg = 180.0;
  /// Shortcut and smooth an exact solution (keeps it valid; kept only if the objective does not get worse).
  /// A fixed amount of work (OMPL's simplifyMax), not a time budget: the same seed gives the same path
  /// under any machine load. It runs after, and is not counted in, `time_s`.
  bool simplify = true;
};

/// @brief A start or goal pose put on the surface.
struct SnappedPose {
  Eigen::Vector4d pose = Eigen::Vector4d::Zero();  ///< x, y, z (elevated layer), yaw
  std::uint32_t surfel = SurfacePoint::kNone;
  double moved_m = 0.0;  ///< distance from the requested position
};

/// @brief One query set up on SurfelPlanner::simpleSetup() (SurfelPlanner::prepare): the snapped poses, and
/// whether the start's connected region holds the goal.
struct PreparedQuery {
  SnappedPose start, goal;
  bool reachable = true;     ///< start and goal share a connected region (or the check is off)
  std::int32_t region = -1;  ///< the shared region sampled (-1: every traversable surfel)
  Eigen::Vector3d nearest_reachable = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double nearest_reachable_m = std::numeric_limits<double>::quiet_NaN();  ///< its 3-D distance to the goal
  std::string message;                                                    ///< why the goal is unreachable
  double guide_m = std::numeric_limits<double>::quiet_NaN();              ///< length of the sampling guide's route
  double setup_s = 0.0;  ///< snapping, regions on first use, the query's sampling
};

/// @brief The outcome of a plan.
///
/// `states` is empty or begins at the snapped start (`start.pose`), for every planner; an approximate solution
/// is a path from the start towards the goal, never one from the goal:
/// - a planner's path that runs from the goal to the start is reversed (when its motions are valid that way);
/// - RRTConnect's approximate solution is the path through its start tree to the start-tree node nearest (3-D)
///   to the goal. (OMPL 1.5.2's RRTConnect can report a goal-tree node instead, with the path from the goal to
///   it.);
/// - any other path that does not begin at the start is discarded: `solved` is false, `states` empty, and
///   `message` says why;
/// - so is an approximate solution that does not leave the start (for RRTConnect: no start-tree node is nearer
///   to the goal than the start itself): no path at all rather than a one-state "path".
/// `goal_gap_m` is always that of the path returned, and simpleSetup()'s solution path is that path too.
struct PlanResult {
  bool solved = false;  ///< a path was returned (exact, or approximate with at least two states)
  bool exact = false;   ///< its end is within goal_tolerance_m (and the heading tolerance) of the goal
  /// The start's connected region does not hold the goal: refused without planning (PlannerOptions::
  /// refuse_unreachable); `message` says where the reachable surface nearest to the goal is.
  bool unreachable = false;
  Eigen::Vector3d nearest_reachable = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double nearest_reachable_m = std::numeric_limits<double>::quiet_NaN();
  double goal_gap_m = 0.0;      ///< 3-D distance from the path's end to the goal
  double length_m = 0.0;        ///< 3-D length of the densely interpolated path
  double cost = 0.0;            ///< integrated surfel cost along it (SCOO's motion cost, cost x m)
  double objective_cost = 0.0;  ///< the planner objective's value of the path
  double time_s = 0.0;          ///< planning time
  double setup_s = 0.0;         ///< the query's set-up before planning (PreparedQuery::setup_s)
  std::string planner;
  SnappedPose start, goal;
  std::vector<Eigen::Vector4d> states;  ///< x, y, z, yaw from the start, at most motion_resolution_m apart
  std::string message;                  ///< why nothing was found, when not solved
};

/// @brief One call from a SurfelMap and a RobotModel to a ready ompl::geometric::SimpleSetup: space,
/// validity checker, motion validator, samplers and objective. Use plan() or take simpleSetup() and drive
/// OMPL yourself. Not thread-safe itself (one planning query at a time), but the OMPL planners it runs may
/// use several threads internally.
class SURFEL_NAV_OMPL_EXPORT SurfelPlanner {
public:
  /// @throws ParameterError for an invalid robot or options (unknown planner name, ...).
  SurfelPlanner(std::shared_ptr<const SurfelMap> map, const RobotModel& robot, const PlannerOptions& options = {});

  /// Snaps (x, y, z, yaw) to the surface layer nearest to it.
  /// @throws PlanningError when no traversable surface is within snap_tolerance_m (saying how far the nearest
  /// one is and why the nearby surface is refused) or when the state is invalid (body collision).
  SnappedPose snap(const Eigen::Vector4d& pose, const char* what = "pose") const;

  /// Sets up the query on simpleSetup() as plan() does, without planning: snaps the start and the goal,
  /// compares their connected regions, sets the start, a SurfelGoal (position and heading tolerance) and the
  /// query's sampling (the shared region). For driving OMPL yourself, e.g. from
  /// ompl::tools::Benchmark's pre-run event. When `reachable` is false nothing is set.
  /// @throws PlanningError for a start or goal that cannot be snapped.
  PreparedQuery prepare(const Eigen::Vector4d& start, const Eigen::Vector4d& goal);

  /// Plans from start to goal (x, y, z, yaw), within options().time_s. An unreachable goal
  /// (PlanResult::unreachable) is answered without planning, in milliseconds.
  /// @throws PlanningError for a start or goal that cannot be snapped.
  PlanResult plan(const Eigen::Vector4d& start, const Eigen::Vector4d& goal);

  /// Applies the options' settings of the planner itself (PlannerOptions::range_m) to `planner`, allocated on
  /// simpleSetup()'s space information (allocatePlanner), as plan() does before it solves. It also turns BIT*'s
  /// graph pruning off (OMPL 1.5.2's BIT* can segfault after pruning a vertex of its solution).
  void configurePlanner(ompl::base::Planner& planner) const;

  const std::shared_ptr<ompl::geometric::SimpleSetup>& simpleSetup() const { return ss_; }
  const std::shared_ptr<ElevationStateSpace>& space() const { return space_; }
  const Traversability& traversability() const { return *trav_; }
  const PlannerOptions& options() const { return options_; }
  const RobotModel& robot() const { return robot_; }

  /// Integrated surfel cost (cost x m) and 3-D length of a polyline of states.
  double pathCost(const std::vector<Eigen::Vector4d>& states) const;

private:
  /// The sampling of one query (PlannerOptions: surfel or uniform, cost weighting; `region` >= 0 restricts
  /// it to that connected region), handed to OMPL's per-problem sampler allocators.
  void useSampling(std::int32_t region, const std::vector<std::uint32_t>& guide = {});

  /// The solved problem's path, made to begin at `start` (see PlanResult::states); it replaces OMPL's record
  /// of the solution when it differs. False, with the reason in `message`, when there is none.
  bool solutionFromStart(const ompl::base::State* start, const Eigen::Vector3d& goal, bool* exact,
                         ompl::geometric::PathGeometric* path, std::string* message) const;

  std::shared_ptr<const Traversability> trav_;
  RobotModel robot_;
  PlannerOptions options_;
  std::shared_ptr<ElevationStateSpace> space_;
  std::shared_ptr<ompl::geometric::SimpleSetup> ss_;
  std::shared_ptr<SurfelValidityChecker> checker_;
  /// The distribution of unrestricted queries (PlannerOptions' weighting over every traversable surfel),
  /// built once with the planner; a query restricted to a region uses its region's (region_distributions_).
  std::shared_ptr<const SurfelDistribution> unrestricted_;
  /// The region-restricted distributions built so far, one a region (a query set-up builds its region's once).
  std::map<std::int32_t, std::shared_ptr<const SurfelDistribution>> region_distributions_;
};

/// @brief PlannerOptions described as the map's and the robot's parameters are (surfel_nav/map/parameters.hpp),
/// keys "planner.*"; SurfelPlanner checks its options against it.
SURFEL_NAV_OMPL_EXPORT const std::vector<ParameterInfo>& plannerParameterTable();
/// @brief The entry of `key` ("planner.time_s") in plannerParameterTable(). @throws ParameterError for an
/// unknown key.
SURFEL_NAV_OMPL_EXPORT const ParameterInfo& plannerParameterInfo(const std::string& key);

/// @brief Names accepted by PlannerOptions::planner (canonical spelling).
SURFEL_NAV_OMPL_EXPORT std::vector<std::string> plannerNames();

/// @brief The canonical spelling of a planner name, matched ignoring case, '_', '-' and ' ', with '*' read as
/// "star" ("rrt*", "RRT_star" -> "RRTstar"; "KPIECE" -> "KPIECE1"; "APS" -> "AnytimePathShortening").
/// @throws ParameterError for an unknown name, listing the known ones.
SURFEL_NAV_OMPL_EXPORT std::string canonicalPlannerName(const std::string& name);

/// @brief Allocates an OMPL geometric planner by name. @throws ParameterError for an unknown name.
SURFEL_NAV_OMPL_EXPORT ompl::base::PlannerPtr allocatePlanner(const ompl::base::SpaceInformationPtr& si,
                                                              const std::string& name);

}  // namespace surfel_nav
