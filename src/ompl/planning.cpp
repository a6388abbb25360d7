// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/planning.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/planners/AnytimePathShortening.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/ompl/surfel_samplers.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace surfel_nav {
namespace {

/// PlannerOptions::range_m = 0 for the RRT family: the longest motion added at once, in map voxels (d_s).
constexpr double kAutoRangeVoxels = 20.0;

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

/// How a planner uses the route guide (RouteGuide), a tube around the A* chain of surfels from start to goal.
enum class GuideUse {
  none,
  /// Draws just past the tree's progress along the route (SurfelMotionValidator::reportProgressTo). For single
  /// trees grown from the start, which cannot reach into a pocket whose far side they reach first, nor climb a
  /// spiral ramp whose upper turns are nearest to the turns below. Measured (5 s, SE2): RRT* 5/5 pocket goals in
  /// 0.08 s with the guide against 1/5 without; 5/5 on the spiral in 0.6 s against 0/5 (and 0/5 with the whole
  /// tube). SST lost successes with an earlier guide (14/16 against 16/16 on the flat scene); RRTConnect,
  /// whose goal tree would move the guide's progress, does not use it.
  window,
  /// Draws from the whole tube, there being no tree whose progress could move a window: roadmaps grow
  /// everywhere at once. Measured on the hard set's multilevel problems (5 each, time to the first solution,
  /// median): PRM* 0.70 s against 1.80 s on the car park, 1.92 against 3.39 s on the spiral, 0.70 against 3.08 s
  /// on the gallery; unchanged on the scans and pockets.
  whole,
};

GuideUse routeGuideUse(const std::string& planner) {
  if (planner == "RRT" || planner == "RRTstar" || planner == "InformedRRTstar" || planner == "TRRT" ||
      planner == "BITstar")
    return GuideUse::window;
  if (planner == "PRM" || planner == "PRMstar") return GuideUse::whole;
  return GuideUse::none;
}

/// The planners whose automatic range is kAutoRangeVoxels (OMPL's getName()).
bool isRrtFamily(const std::string& planner) {
  return planner == "RRT" || planner == "RRTConnect" || planner == "RRTstar" || planner == "InformedRRTstar" ||
         planner == "TRRT";
}

template <class P>
PlannerFactory make() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

/// Canonical name -> factory; the one place that knows OMPL's planner classes.
const std::vector<std::pair<std::string, PlannerFactory>>& planners() {
  static const std::vector<std::pair<std::string, PlannerFactory>> table = {
      {"PRM", make<og::PRM>()},
      {"PRMstar", make<og::PRMstar>()},
      {"LazyPRM", make<og::LazyPRM>()},
      {"LazyPRMstar", make<og::LazyPRMstar>()},
      {"RRT", make<og::RRT>()},
      {"RRTConnect", make<og::RRTConnect>()},
      {"RRTstar", make<og::RRTstar>()},
      {"InformedRRTstar", make<og::InformedRRTstar>()},
      {"BITstar", make<og::BITstar>()},
      {"FMT", make<og::FMT>()},
      {"KPIECE1", make<og::KPIECE1>()},
      {"BKPIECE1", make<og::BKPIECE1>()},
      {"LBKPIECE1", make<og::LBKPIECE1>()},
      {"SBL", make<og::SBL>()},
      {"EST", make<og::EST>()},
      {"ProjEST", make<og::ProjEST>()},
      {"SST", make<og::SST>()},
      {"TRRT", make<og::TRRT>()},
      {"AnytimePathShortening",
       [](const ob::SpaceInformationPtr& si) -> ob::PlannerPtr {
         auto aps = std::make_shared<og::AnytimePathShortening>(si);
         ob::PlannerPtr connect = std::make_shared<og::RRTConnect>(si), prm = std::make_shared<og::PRMstar>(si);
         aps->addPlanner(connect);
         aps->addPlanner(prm);
         return aps;
       }},
  };
  return table;
}

std::string normalise(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '*') {
      out += "star";
    } else if (c != '_' && c != '-' && c != ' ') {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  if (out == "kpiece") out = "kpiece1";
  if (out == "aps") out = "anytimepathshortening";
  return out;
}

const PlannerFactory* findPlanner(const std::string& name, std::string* canonical = nullptr) {
  const std::string key = normalise(name);
  for (const auto& [n, f] : planners())
    if (normalise(n) == key) {
      if (canonical) *canonical = n;
      return &f;
    }
  return nullptr;
}

std::string unknownPlanner(const std::string& name) {
  std::string msg = "unknown planner '" + name + "'; known planners:";
  for (const auto& n : plannerNames()) msg += " " + n;
  return msg;
}

Eigen::Vector4d poseOf(const ob::State* s) {
  const auto* e = s->as<ElevationStateSpace::StateType>();
  return {e->getX(), e->getY(), e->getZ(), e->getYaw()};
}

std::string fmt(const Eigen::Vector3d& p) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return o.str();
}

/// `s` is the start state `start` (a copy of it: the planners copy the problem's start into their trees).
bool isState(const ob::State* s, const ob::State* start) {
  const Eigen::Vector4d a = poseOf(s), b = poseOf(start);
  return (a.head<3>() - b.head<3>()).norm() <= 1e-9 && std::abs(std::remainder(a[3] - b[3], 2.0 * M_PI)) <= 1e-9;
}

/// RRTConnect's start tree as its PlannerData gives it (RRTConnect::getPlannerData: start-tree vertices tagged
/// 1 with edges parent -> child, goal-tree vertices tagged 2): the path from the start to the start-tree node
/// nearest (3-D) to `goal`. Its motions were all checked from parent to child when the tree grew. Empty when
/// that node is the start itself.
og::PathGeometric startTreePath(const og::SimpleSetup& ss, const Eigen::Vector3d& goal) {
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ob::PlannerData data(si);
  ss.getPlanner()->getPlannerData(data);
  unsigned int best = ob::PlannerData::INVALID_INDEX;
  double best_d = std::numeric_limits<double>::infinity();
  for (unsigned int i = 0; i < data.numVertices(); ++i) {
    if (data.getVertex(i).getTag() != 1) continue;
    const double d = (poseOf(data.getVertex(i).getState()).head<3>() - goal).norm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  og::PathGeometric path(si);
  if (best == ob::PlannerData::INVALID_INDEX || data.isStartVertex(best)) return path;
  std::vector<unsigned int> chain{best}, parents;
  while (!data.isStartVertex(chain.back())) {
    data.getIncomingEdges(chain.back(), parents);
    // The one parent in the start tree (a goal-tree vertex only ever has a start-tree vertex as its source
    // through the connection edge of a solved query).
    auto it =
        std::find_if(parents.begin(), parents.end(), [&](unsigned int v) { return data.getVertex(v).getTag() == 1; });
    if (it == parents.end() || chain.size() > data.numVertices()) return og::PathGeometric(si);  // not a tree
    chain.push_back(*it);
  }
  for (auto v = chain.rbegin(); v != chain.rend(); ++v) path.append(data.getVertex(*v).getState());
  return path;
}

}  // namespace

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const auto& p : planners()) names.push_back(p.first);
  return names;
}

std::string canonicalPlannerName(const std::string& name) {
  std::string canonical;
  if (!findPlanner(name, &canonical)) throw ParameterError(unknownPlanner(name));
  return canonical;
}

ob::PlannerPtr allocatePlanner(const ob::SpaceInformationPtr& si, const std::string& name) {
  const PlannerFactory* f = findPlanner(name);
  if (!f) throw ParameterError(unknownPlanner(name));
  ob::PlannerPtr planner = (*f)(si);
  // OMPL 1.5.2's BIT* (and ABIT*) can prune a vertex of its own solution and then segfault in
  // bestPathFromGoalToStart (OMPL issues #1317, #949): 7 of 40 runs of a lone_star_tls problem at 1 s, none of
  // 40 with pruning off. Pruning only starts once a solution exists, so this costs no success, only some speed
  // of the later improvement.
  if (planner->params().hasParam("use_graph_pruning")) planner->params().setParam("use_graph_pruning", "0");
  return planner;
}

SurfelPlanner::SurfelPlanner(std::shared_ptr<const SurfelMap> map, const RobotModel& robot,
                             const PlannerOptions& options)
    : robot_(robot), options_(options) {
  if (!findPlanner(options.planner, &options_.planner)) throw ParameterError(unknownPlanner(options.planner));
  // Ranges and messages: plannerParameterTable().
  const auto check = [](const char* key, double v) { plannerParameterInfo(key).check(v); };
  check("planner.time_s", options.time_s);
  check("planner.snap_tolerance_m", options.snap_tolerance_m);
  check("planner.goal_tolerance_m", options.goal_tolerance_m);
  check("planner.cost_weight", options.cost_weight);
  check("planner.goal_heading_tolerance_deg", options.goal_heading_tolerance_deg);
  check("planner.guide_sampling_fraction", options.guide_sampling_fraction);
  check("planner.guide_radius_m", options.guide_radius_m);
  check("planner.guide_window_m", options.guide_window_m);
  check("planner.range_m", options.range_m);
  trav_ = std::make_shared<Traversability>(std::move(map), robot);
  space_ = std::make_shared<ElevationStateSpace>(trav_);
  ss_ = std::make_shared<og::SimpleSetup>(space_);
  const ob::SpaceInformationPtr& si = ss_->getSpaceInformation();
  checker_ = std::make_shared<SurfelValidityChecker>(si);
  ss_->setStateValidityChecker(checker_);
  si->setMotionValidator(std::make_shared<SurfelMotionValidator>(si));
  ss_->setOptimizationObjective(makeObjective(si, options.objective, options.cost_weight));
  useSampling(-1);
  // The regions are a one-time cost of the map and the robot, paid here rather than by the first query.
  if (options_.refuse_unreachable || options_.restrict_to_start_region) trav_->regions();
}

void SurfelPlanner::useSampling(std::int32_t region, const std::vector<std::uint32_t>& guide) {
  // A distribution of its own, handed to OMPL for this problem; the space's default one when it is the same.
  const ob::SpaceInformationPtr& si = ss_->getSpaceInformation();
  auto* motions = dynamic_cast<SurfelMotionValidator*>(si->getMotionValidator().get());
  if (motions) motions->reportProgressTo(nullptr);
  if (!options_.surfel_sampling) {
    space_->setStateSamplerAllocator(uniformStateSamplerAllocator());
    si->clearValidStateSamplerAllocator();
    return;
  }
  if (!unrestricted_)
    unrestricted_ = options_.cost_weighted_sampling
                        ? std::make_shared<const SurfelDistribution>(*trav_, /*cost_weighted=*/true, /*region=*/-1)
                        : space_->surfelDistribution();
  std::shared_ptr<const SurfelDistribution> dist = unrestricted_;
  if (region >= 0) {
    std::shared_ptr<const SurfelDistribution>& restricted = region_distributions_[region];
    if (!restricted)
      restricted = std::make_shared<const SurfelDistribution>(*trav_, options_.cost_weighted_sampling, region);
    dist = restricted;
  }
  std::shared_ptr<const RouteGuide> route_guide;
  const GuideUse use = routeGuideUse(options_.planner);
  if (!guide.empty() && options_.guide_sampling_fraction > 0.0 && use != GuideUse::none) {
    const double window = use == GuideUse::window ? options_.guide_window_m : std::numeric_limits<double>::infinity();
    // The tube holds what the chain reaches without crossing a seam: a strip of a lidar scan beside the chain
    // but joined to it only far back would draw the tree there and move the guide's progress past it.
    const std::vector<std::uint32_t> near = trav_->corridor(guide, options_.guide_radius_m);
    route_guide = std::make_shared<const RouteGuide>(
        trav_->map(), guide, options_.guide_radius_m, window,
        [&](std::uint32_t i) { return dist->allows(i) && std::binary_search(near.begin(), near.end(), i); });
    dist = dist->withGuide(route_guide, options_.guide_sampling_fraction);
  }
  // The guide's window follows the tree; the whole tube stays where it is.
  if (motions) motions->reportProgressTo(use == GuideUse::window ? route_guide : nullptr);
  space_->setStateSamplerAllocator(surfelStateSamplerAllocator(dist));
  si->setValidStateSamplerAllocator(surfelValidStateSamplerAllocator(dist));
}

void SurfelPlanner::configurePlanner(ob::Planner& planner) const {
  if (!planner.params().hasParam("range")) return;
  double range = options_.range_m;
  if (!(range > 0.0)) {
    // Automatic: the RRT family extends at most kAutoRangeVoxels d_s at once, or OMPL's fifth of the space's
    // extent where that is shorter. A terrain-following motion of OMPL's 14.5 m on the spiral rarely stays on
    // the ramp, and RRTConnect's extensions are all-or-nothing: it solved 2 of 5 hard spiral problems in 5 s,
    // 5 of 5 with 4 m (and as often or faster on the other hard sets); guided RRT* did not change.
    if (!isRrtFamily(planner.getName())) return;  // the other planners: OMPL's choice
    range = std::min(0.2 * planner.getSpaceInformation()->getMaximumExtent(),
                     kAutoRangeVoxels * trav_->map().params().sampling_voxel_m);
  }
  planner.params().setParam("range", std::to_string(range));
}

SnappedPose SurfelPlanner::snap(const Eigen::Vector4d& pose, const char* what) const {
  const Eigen::Vector3d p = pose.head<3>();
  if (!pose.allFinite()) throw PlanningError(std::string(what) + " has a non-finite coordinate");
  const SurfelMap& map = trav_->map();
  const double tol = options_.snap_tolerance_m;
  const SurfacePoint sp = map.snap(p, tol, [&](std::uint32_t i) { return trav_->traversable(i); });
  // A pose on ground the robot cannot use (under a ceiling, say) is refused with that ground's reason, not moved
  // within the tolerance to another layer (the ceiling's top): the surface nearest the pose is non-traversable
  // and more than a step away from the traversable one. Distances to the surfaces themselves, not to their
  // layers d_e above: on a slab thinner than 2 d_e a pose on the top is nearer the underside's layer.
  const SurfacePoint nearest = map.snap(p, tol);
  const auto ground = [&](const SurfacePoint& s) {
    return Eigen::Vector3d(s.position - map.params().elevation_m * map.surfel(s.surfel).normal.cast<double>());
  };
  const bool other_layer = sp && nearest && !trav_->traversable(nearest.surfel) &&
                           (ground(nearest) - p).norm() < (ground(sp) - p).norm() &&
                           std::abs(nearest.position.z() - sp.position.z()) > trav_->robot().max_step_m;
  if (!sp || other_layer) {
    std::ostringstream msg;
    msg << what << " " << fmt(p);
    if (other_layer)
      msg << " is on ground this robot cannot use";
    else
      msg << " is not within " << tol << " m of traversable ground";
    const SurfacePoint any = map.snap(p, 1e9);
    const SurfacePoint trav = map.snap(p, 1e9, [&](std::uint32_t i) { return trav_->traversable(i); });
    if (any && (any.position - p).norm() <= tol)
      msg << "; the surface there is non-traversable (" << CostCritics::describe(trav_->failed(any.surfel)) << ")";
    if (trav)
      msg << "; the nearest traversable surface is " << (trav.position - p).norm() << " m away at "
          << fmt(trav.position);
    else
      msg << "; the map has no traversable surface for this robot";
    throw PlanningError(msg.str());
  }
  SnappedPose out;
  out.surfel = sp.surfel;
  out.pose << sp.position, pose[3];
  Validity v = checker_->explain(sp.position, pose[3], true);
  if (!v) {  // the layer point may fall into a neighbour's cell: use the surfel's own elevated centre
    const Eigen::Vector3d e = map.elevatedPosition(sp.surfel);
    const Validity ve = checker_->explain(e, pose[3], true);
    if (!ve)
      throw PlanningError(std::string(what) + " " + fmt(p) + " snaps to " + fmt(sp.position) +
                          ", which is invalid: " + v.describe());
    out.pose.head<3>() = e;
  }
  out.moved_m = (out.pose.head<3>() - p).norm();
  return out;
}

double SurfelPlanner::pathCost(const std::vector<Eigen::Vector4d>& states) const {
  return trav_->costAlong(states.size(), [&](std::size_t k) -> Eigen::Vector3d { return states[k].head<3>(); });
}

bool SurfelPlanner::solutionFromStart(const ob::State* start, const Eigen::Vector3d& goal, bool* exact,
                                      og::PathGeometric* path, std::string* message) const {
  const ob::ProblemDefinitionPtr& pdef = ss_->getProblemDefinition();
  *path = ss_->getSolutionPath();
  const std::size_t n = path->getStateCount();
  bool changed = false;
  // A path that runs goal to start is turned round, if its motions are valid that way (Dubins curves are not).
  if (n > 0 && !isState(path->getState(0), start) && isState(path->getState(n - 1), start)) {
    og::PathGeometric reversed(*path);
    reversed.reverse();
    if (reversed.check()) {
      *path = reversed;
      changed = true;
    }
  }
  const bool from_start = n > 0 && isState(path->getState(0), start);
  // RRTConnect (OMPL 1.5.2, RRTConnect::solve) can report as its approximate solution a goal-tree motion, with
  // the path from the goal to it; it also measures its approximate solutions in the state space's distance,
  // not the 3-D goal gap that PlanResult reports. Its approximate result is therefore always rebuilt from the
  // start tree: the path to the start-tree node nearest the goal.
  const bool rrt_connect = dynamic_cast<const og::RRTConnect*>(ss_->getPlanner().get()) != nullptr;
  if (rrt_connect && (!*exact || !from_start)) {
    *path = startTreePath(*ss_, goal);
    *exact = false;
    changed = true;
  } else if (!from_start) {
    pdef->clearSolutionPaths();
    *message = "no solution: " + options_.planner + " returned a path that does not begin at the start (" +
               (n > 0 ? "but at " + fmt(poseOf(path->getState(0)).head<3>()) : std::string("an empty one")) +
               "); it was discarded";
    return false;
  }
  if (!*exact && path->getStateCount() < 2) {  // an approximate "path" that stays at the start
    pdef->clearSolutionPaths();
    *message = "no solution: no state that " + options_.planner +
               " reached from the start is nearer to the goal than the start itself";
    return false;
  }
  if (changed) {  // OMPL's record of the solution is the path returned, for simpleSetup() users
    double difference = 0.0;
    ss_->getGoal()->isSatisfied(path->getState(path->getStateCount() - 1), &difference);
    pdef->clearSolutionPaths();
    pdef->addSolutionPath(std::make_shared<og::PathGeometric>(*path), !*exact, *exact ? 0.0 : difference,
                          ss_->getPlanner()->getName());
  }
  return true;
}

PreparedQuery SurfelPlanner::prepare(const Eigen::Vector4d& start, const Eigen::Vector4d& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  PreparedQuery q;
  q.start = snap(start, "start");
  q.goal = snap(goal, "goal");
  ss_->clear();
  ss_->getProblemDefinition()->clearStartStates();
  if (options_.refuse_unreachable || options_.restrict_to_start_region) {
    const std::vector<std::int32_t> from = trav_->regionsAt(q.start.pose.head<3>());
    const std::vector<std::int32_t> to = trav_->regionsAt(q.goal.pose.head<3>());
    std::vector<std::int32_t> shared;
    std::set_intersection(from.begin(), from.end(), to.begin(), to.end(), std::back_inserter(shared));
    if (shared.empty() && options_.refuse_unreachable) {
      q.reachable = false;
      // The reachable surface nearest to the goal: the elevated centres of the start's regions.
      const SurfelMap& map = trav_->map();
      const auto& reg = trav_->regions();
      const Eigen::Vector3d g = q.goal.pose.head<3>();
      for (std::uint32_t i : trav_->traversableIndices()) {
        if (!std::binary_search(from.begin(), from.end(), reg[i])) continue;
        const double d = (map.elevatedPosition(i) - g).norm();
        if (!(d >= q.nearest_reachable_m)) {
          q.nearest_reachable_m = d;
          q.nearest_reachable = map.elevatedPosition(i);
        }
      }
      std::ostringstream msg;
      msg.precision(3);
      msg << "unreachable: the goal " << fmt(g) << " is not in the connected region of the start "
          << fmt(q.start.pose.head<3>()) << " (no motion this robot can make joins them)";
      if (std::isfinite(q.nearest_reachable_m))
        msg << "; the reachable surface nearest to the goal is " << q.nearest_reachable_m << " m from it at "
            << fmt(q.nearest_reachable);
      q.message = msg.str();
      q.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return q;
    }
    if (!shared.empty() && options_.restrict_to_start_region) q.region = shared.front();
  }
  std::vector<std::uint32_t> guide;
  if (options_.surfel_sampling && options_.guide_sampling_fraction > 0.0 &&
      routeGuideUse(options_.planner) != GuideUse::none) {
    const SurfacePoint a = trav_->occupant(q.start.pose.head<3>()), b = trav_->occupant(q.goal.pose.head<3>());
    if (a && b) guide = trav_->route(a.surfel, b.surfel);
    if (!guide.empty()) {
      q.guide_m = 0.0;
      for (std::size_t k = 1; k < guide.size(); ++k)
        q.guide_m += (trav_->map().elevatedPosition(guide[k]) - trav_->map().elevatedPosition(guide[k - 1])).norm();
    }
  }
  useSampling(q.region, guide);
  const ob::SpaceInformationPtr& si = ss_->getSpaceInformation();
  ob::ScopedState<ElevationStateSpace> s(space_);
  s->setXYZYaw(q.start.pose[0], q.start.pose[1], q.start.pose[2], q.start.pose[3]);
  ss_->setStartState(s);
  ss_->setGoal(std::make_shared<SurfelGoal>(si, q.goal.pose, options_.goal_tolerance_m,
                                            options_.goal_heading_tolerance_deg * M_PI / 180.0));
  q.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return q;
}

PlanResult SurfelPlanner::plan(const Eigen::Vector4d& start, const Eigen::Vector4d& goal) {
  PlanResult r;
  r.planner = options_.planner;
  const PreparedQuery q = prepare(start, goal);
  r.start = q.start;
  r.goal = q.goal;
  r.setup_s = q.setup_s;
  if (!q.reachable) {
    r.unreachable = true;
    r.nearest_reachable = q.nearest_reachable;
    r.nearest_reachable_m = q.nearest_reachable_m;
    r.message = q.message;
    return r;
  }
  const ob::SpaceInformationPtr& si = ss_->getSpaceInformation();
  ss_->setPlanner(allocatePlanner(si, options_.planner));
  configurePlanner(*ss_->getPlanner());
  ss_->setup();
  if (options_.time_s <= 0.0) {
    r.message = "zero time budget: nothing planned";
    return r;
  }
  const ob::PlannerStatus status = ss_->solve(options_.time_s);
  r.time_s = ss_->getLastPlanComputationTime();
  if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    r.message = std::string("no solution: ") + status.asString();
    return r;
  }
  bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  og::PathGeometric path(si);
  ob::ScopedState<ElevationStateSpace> s(space_);
  s->setXYZYaw(r.start.pose[0], r.start.pose[1], r.start.pose[2], r.start.pose[3]);
  if (!solutionFromStart(s.get(), r.goal.pose.head<3>(), &exact, &path, &r.message)) return r;
  const ob::OptimizationObjectivePtr& objective = ss_->getOptimizationObjective();
  // Densified along the terrain-following motions at the motion-check resolution: the states the motion
  // validator checks on each edge. Whether each is valid, too: a shortcut's ends are interpolated on old edges
  // at fractions the validator never checked, and can clip the corner of a non-traversable surfel.
  const auto* mv = static_cast<const SurfelMotionValidator*>(si->getMotionValidator().get());
  const auto densify = [&](const og::PathGeometric& p, std::vector<Eigen::Vector4d>& rows) {
    rows.clear();
    bool valid = true;
    ob::State* tmp = si->allocState();
    for (std::size_t k = 0; k < p.getStateCount(); ++k) {
      if (k == 0) {
        rows.push_back(poseOf(p.getState(0)));
        continue;
      }
      const ob::State* a = p.getState(k - 1);
      const ob::State* b = p.getState(k);
      const unsigned int n = mv->steps(a, b);
      for (unsigned int j = 1; j <= n; ++j) {
        space_->interpolate(a, b, static_cast<double>(j) / n, tmp);
        valid = valid && si->isValid(tmp);
        rows.push_back(poseOf(tmp));
      }
    }
    si->freeState(tmp);
    return valid;
  };
  bool densified = false;
  if (options_.simplify && exact) {
    // OMPL's vertex reduction and smoothing ignore the objective: keep the simplified path only if the
    // objective does not get worse (it can, with SCOO), so that simplification never undoes the optimiser,
    // and only if every state of it is valid. Shortcutting and B-spline smoothing put new vertices on old
    // edges, whose parts the validator checked at other fractions; OMPL then repairs the path, and when the
    // repair fails it warns "Solution path may slightly touch on an invalid region". Vertex reduction only
    // joins vertices, every new edge checked state by state, so it is the fallback.
    og::PathSimplifier simplifier(si, ss_->getGoal(), objective);
    const auto accept = [&](const og::PathGeometric& simplified) {
      if (objective->isCostBetterThan(path.cost(objective), simplified.cost(objective))) return false;
      if (!densify(simplified, r.states)) return false;
      path = simplified;
      return densified = true;
    };
    // A fixed amount of work, not a time budget, so that the same seed gives the same path under any load:
    // up to 6 rounds of vertex reduction, 6 of shortcutting and B-spline smoothing (OMPL's simplifyMax).
    og::PathGeometric simplified = path;
    simplifier.simplifyMax(simplified);
    if (!accept(simplified)) {
      simplified = path;
      simplifier.reduceVertices(simplified);
      accept(simplified);
    }
  }
  r.objective_cost = path.cost(objective).value();
  if (!densified) densify(path, r.states);
  for (std::size_t k = 1; k < r.states.size(); ++k)
    r.length_m += (r.states[k].head<3>() - r.states[k - 1].head<3>()).norm();
  r.cost = pathCost(r.states);
  r.goal_gap_m = (r.states.back().head<3>() - r.goal.pose.head<3>()).norm();
  r.solved = true;
  const auto* goal_region = static_cast<const SurfelGoal*>(ss_->getGoal().get());
  ob::ScopedState<ElevationStateSpace> end(space_);
  end->setXYZYaw(r.states.back()[0], r.states.back()[1], r.states.back()[2], r.states.back()[3]);
  r.exact = exact && r.goal_gap_m < options_.goal_tolerance_m + 1e-9 && goal_region->isSatisfied(end.get());
  if (!r.exact) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "approximate solution: the path ends " << std::to_string(r.goal_gap_m) << " m from the goal";
    if (goal_region->headingGap(end.get()) > options_.goal_heading_tolerance_deg * M_PI / 180.0 + 1e-12)
      msg << ", " << goal_region->headingGap(end.get()) * 180.0 / M_PI << " deg off its heading";
    r.message = msg.str();
  }
  return r;
}

}  // namespace surfel_nav
