// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The route guide follows the tree (RouteGuide, SurfelMotionValidator::reportProgressTo): its draws stay within
// its window past the furthest point a valid motion reached, and move with it. RRT* climbs the spiral ramp with
// it, where the tree's nearest nodes to samples up the ramp are on the turn below. BIT* and Informed RRT* draw
// from the problem's sampler (problemInformedSampler), not from the space's default one.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/ompl/route_guide.hpp"
#include "surfel_nav/ompl/surfel_cost_objective.hpp"
#include "surfel_nav/ompl/surfel_validity.hpp"
#include "surfel_nav/scenes/scenes.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const bool kQuiet = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return true;
}();

std::shared_ptr<const SurfelMap> flatMap() { return test::sceneMap("flat"); }

/// The surfels of a straight route along y = 0 from x = -15 to x = 15 on the flat scene, one per 0.2 m.
std::vector<std::uint32_t> straightRoute(const SurfelMap& map) {
  std::vector<std::uint32_t> route;
  for (double x = -15.0; x <= 15.0 + 1e-9; x += 0.2) {
    const SurfacePoint p = map.snap({x, 0.0, 0.0}, 0.5);
    if (p && (route.empty() || route.back() != p.surfel)) route.push_back(p.surfel);
  }
  return route;
}

TEST(RouteGuide, DrawsFromTheWindowPastItsProgressAndMovesWithIt) {
  const auto map = flatMap();
  const std::vector<std::uint32_t> route = straightRoute(*map);
  const double radius = 1.0, window = 4.0;
  RouteGuide guide(*map, route, radius, window, [](std::uint32_t) { return true; });
  ASSERT_FALSE(guide.empty());
  EXPECT_GE(guide.length(), 30.0 - 0.3);
  EXPECT_LE(guide.length(), 36.0) << "the surfels' centres zigzag a little";
  const auto drawnX = [&](double* lo, double* hi) {
    *lo = std::numeric_limits<double>::infinity();
    *hi = -*lo;
    for (int k = 0; k < 2000; ++k) {
      double heading = std::numeric_limits<double>::quiet_NaN();
      const std::uint32_t i = guide.draw((k + 0.5) / 2000.0, &heading);
      EXPECT_NEAR(heading, 0.0, 0.25) << "along the route, +x";
      const Eigen::Vector3d p = map->elevatedPosition(i);
      EXPECT_LE(std::abs(p.y()), radius + 0.2) << "inside the tube (the route's centres are within d_s of y = 0)";
      *lo = std::min(*lo, p.x());
      *hi = std::max(*hi, p.x());
    }
  };
  double lo = 0.0, hi = 0.0;
  drawnX(&lo, &hi);  // no progress yet: the start's end of the tube
  EXPECT_GE(lo, -15.0 - radius - 0.25);
  EXPECT_LE(hi, -15.0 + window + radius + 0.25);
  EXPECT_GT(hi, -15.0 + window - 0.5) << "the whole window is drawn";

  // A valid motion reached x = -5 (arc 10): the window moves there.
  const SurfacePoint at = map->snap({-5.0, 0.0, 0.0}, 0.5);
  ASSERT_TRUE(at);
  guide.reached(at.surfel);
  EXPECT_NEAR(guide.progress(), 10.0, 1.5);
  drawnX(&lo, &hi);
  EXPECT_GE(lo, -5.0 - 2.0 * radius - 0.25);
  EXPECT_LE(hi, -5.0 + window + radius + 0.25);
  EXPECT_GT(lo, -15.0 + window) << "no longer at the start";

  // Progress never goes back, and a surfel off the tube changes nothing.
  guide.reached(route.front());
  EXPECT_NEAR(guide.progress(), 10.0, 1.5);
  const SurfacePoint off = map->snap({0.0, 10.0, 0.0}, 0.5);
  ASSERT_TRUE(off);
  guide.reached(off.surfel);
  EXPECT_NEAR(guide.progress(), 10.0, 1.5);
}

TEST(RouteGuide, RefusesAnEmptyRouteAndABadWindow) {
  const auto map = flatMap();
  const auto all = [](std::uint32_t) { return true; };
  EXPECT_THROW(RouteGuide(*map, {}, 1.0, 4.0, all), ParameterError);
  EXPECT_THROW(RouteGuide(*map, straightRoute(*map), 1.0, 0.0, all), ParameterError);
  EXPECT_THROW(RouteGuide(*map, straightRoute(*map), std::nan(""), 4.0, all), ParameterError);
}

/// The motion validator reports each valid motion's ends to the query's guide: after a query is prepared for a
/// single-tree planner, checking a valid motion along the route moves the guide's window.
TEST(RouteGuide, TheMotionValidatorReportsValidMotionsToTheQuerysGuide) {
  PlannerOptions opt;
  opt.planner = "RRTstar";
  SurfelPlanner planner(flatMap(), RobotModel{}, opt);
  const PreparedQuery q = planner.prepare({-15.0, 0.0, 0.0, 0.0}, {15.0, 0.0, 0.0, 0.0});
  ASSERT_TRUE(q.reachable);
  EXPECT_NEAR(q.guide_m, 30.0, 1.0);
  const ob::SpaceInformationPtr& si = planner.simpleSetup()->getSpaceInformation();
  const ob::StateSamplerPtr sampler = si->allocStateSampler();
  ob::ScopedState<ElevationStateSpace> s(planner.space());
  // Before any motion: guide draws near the start (a third of the draws; the rest anywhere).
  const auto nearStart = [&] {
    int n = 0;
    for (int k = 0; k < 600; ++k) {
      sampler->sampleUniform(s.get());
      n += s->getX() < -15.0 + opt.guide_window_m + opt.guide_radius_m + 0.3 && std::abs(s->getY()) <= 1.3;
    }
    return n;
  };
  EXPECT_GT(nearStart(), 120) << "about 0.3 x 600 guide draws, plus the uniform ones that land there";
  ob::ScopedState<ElevationStateSpace> a(planner.space()), b(planner.space());
  a->setXYZYaw(-15.0, 0.0, q.start.pose.z(), 0.0);
  b->setXYZYaw(0.0, 0.0, q.start.pose.z(), 0.0);
  ASSERT_TRUE(si->checkMotion(a.get(), b.get()));
  EXPECT_LT(nearStart(), 60) << "the window moved to x = 0";
}

/// Roadmap planners (PRM, PRM*) grow everywhere at once: their guide draws from the whole tube, and valid motions
/// do not move it.
TEST(RouteGuide, RoadmapPlannersDrawFromTheWholeTube) {
  for (const char* name : {"PRMstar", "RRTstar"}) {
    PlannerOptions opt;
    opt.planner = name;
    SurfelPlanner planner(flatMap(), RobotModel{}, opt);
    const PreparedQuery q = planner.prepare({-15.0, 0.0, 0.0, 0.0}, {15.0, 0.0, 0.0, 0.0});
    ASSERT_TRUE(q.reachable);
    EXPECT_NEAR(q.guide_m, 30.0, 1.0) << name;
    const ob::SpaceInformationPtr& si = planner.simpleSetup()->getSpaceInformation();
    const ob::StateSamplerPtr sampler = si->allocStateSampler();
    ob::ScopedState<ElevationStateSpace> s(planner.space());
    // Draws in the tube's last 5 m (x in [10, 15], |y| <= 1.3): 5 m of the 30 m tube get a sixth of the guide's
    // 0.3 x 1200 draws from the whole tube, none from a window at the start; the rest land there in proportion
    // to the area (about 13 m^2 of the flat scene's).
    const auto nearGoal = [&] {
      int n = 0;
      for (int k = 0; k < 1200; ++k) {
        sampler->sampleUniform(s.get());
        n += s->getX() > 10.0 && s->getX() < 15.0 + opt.guide_radius_m + 0.3 && std::abs(s->getY()) <= 1.3;
      }
      return n;
    };
    const int before = nearGoal();
    ob::ScopedState<ElevationStateSpace> a(planner.space()), b(planner.space());
    a->setXYZYaw(-15.0, 0.0, q.start.pose.z(), 0.0);
    b->setXYZYaw(8.0, 0.0, q.start.pose.z(), 0.0);
    ASSERT_TRUE(si->checkMotion(a.get(), b.get()));
    const int after = nearGoal();
    if (std::string(name) == "PRMstar") {
      EXPECT_GT(before, 45) << "about 60 guide draws in the last 5 m, plus the uniform ones";
      EXPECT_GT(after, 45) << "a valid motion does not move the whole tube";
      EXPECT_LT(after, 120) << "nor does it narrow it to a window";
    } else {
      EXPECT_LT(before, 30) << "RRT*'s window is at the start";
      EXPECT_GT(after, before + 60) << "the window moved to [7, 12]: 2 m of its 5 m in the last 5 m of the tube";
    }
  }
}

/// RRT* from the ground to the top deck of the spiral: 2.5 turns of a ramp, each turn nearest to the one below.
/// With the guide each seed arrives well inside the budget (measured 0.03-0.6 s on the hard set's spiral
/// problems; 0/5 without it and with the earlier whole-tube guide).
TEST(Spiral, RrtStarClimbsTheHelixWithTheRouteGuide) {
  const SceneQuery q = makeScene("spiral").queries.at(0);
  ASSERT_EQ(q.name, "ground_to_top_deck");
  const auto map = test::sceneMap("spiral");
  int exact = 0;
  for (int run = 0; run < 3; ++run) {  // three runs of OMPL's random numbers, one after the other
    PlannerOptions opt;
    opt.planner = "RRTstar";
    SurfelPlanner planner(map, RobotModel{}, opt);
    const PreparedQuery p = planner.prepare(q.start, q.goal);
    ASSERT_TRUE(p.reachable);
    const auto& ss = planner.simpleSetup();
    ss->setPlanner(allocatePlanner(ss->getSpaceInformation(), "RRTstar"));
    ss->getOptimizationObjective()->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    ss->setup();
    const bool solved = ss->solve(20.0) == ob::PlannerStatus::EXACT_SOLUTION;
    exact += solved;
    if (solved) {
      og::PathGeometric path = ss->getSolutionPath();
      double top = -1e9, length = 0.0;
      for (std::size_t k = 0; k < path.getStateCount(); ++k)
        top = std::max(top, path.getState(k)->as<ElevationStateSpace::StateType>()->getZ());
      length = path.length();
      EXPECT_GT(top, q.goal.z() - 0.5) << "it ends on the top deck";
      EXPECT_GT(length, (q.goal.head<2>() - q.start.head<2>()).norm() + 20.0) << "round the helix, not straight up";
    }
  }
  EXPECT_EQ(exact, 3) << "RRT* with the route guide, 3 runs";
}

/// BIT* draws its batches through the objective's informed sampler. OMPL 1.5's RejectionInfSampler uses the
/// space's default sampler (every traversable surfel) whatever the problem set; problemInformedSampler uses the
/// problem's: OMPL's uniform sampler over the bounds when surfel sampling is off, the surfels otherwise.
TEST(InformedSampling, DrawsFromTheProblemsSampler) {
  for (const bool surfel : {true, false}) {
    PlannerOptions opt;
    opt.planner = "BITstar";
    opt.surfel_sampling = surfel;
    SurfelPlanner planner(flatMap(), RobotModel{}, opt);
    planner.prepare({-15.0, 0.0, 0.0, 0.0}, {15.0, 0.0, 0.0, 0.0});
    const auto& ss = planner.simpleSetup();
    const ob::InformedSamplerPtr informed =
        ss->getOptimizationObjective()->allocInformedStateSampler(ss->getProblemDefinition(), 100);
    ob::ScopedState<ElevationStateSpace> s(planner.space());
    const double layer = flatMap()->params().elevation_m;
    int on_layer = 0;
    for (int k = 0; k < 200; ++k) {
      ASSERT_TRUE(informed->sampleUniform(s.get(), ob::Cost(std::numeric_limits<double>::infinity())));
      on_layer += std::abs(s->getZ() - layer) < 0.05;
    }
    if (surfel)
      EXPECT_EQ(on_layer, 200) << "every sample on an elevated surfel";
    else
      EXPECT_LT(on_layer, 100) << "uniform over the bounds' height";
  }
}

// BIT* asks its informed sampler for states in [lower bound, max) each batch, the lower bound being the space's
// distance from the start to the goal state. Our heuristic (distance from the start + the goal region's 3-D gap)
// is below that bound between start and goal, where a goal heading opposite the start's makes the space's
// distance 0.5 pi longer: applying the bound rejected every sample between them (the spiral's ramp under its
// goal, where BIT* stopped). Samples between start and goal must come as often as without the bound.
TEST(InformedSampling, BitStarsLowerBoundDoesNotEmptyTheRegionBetweenStartAndGoal) {
  PlannerOptions opt;
  opt.planner = "BITstar";
  opt.guide_sampling_fraction = 0.0;  // plain surfel sampling: the count below is the area's share
  SurfelPlanner planner(flatMap(), RobotModel{}, opt);
  const PreparedQuery q = planner.prepare({-15.0, 0.0, 0.0, 0.0}, {15.0, 0.0, 0.0, M_PI});
  const auto& ss = planner.simpleSetup();
  const ob::InformedSamplerPtr informed =
      ss->getOptimizationObjective()->allocInformedStateSampler(ss->getProblemDefinition(), 100);
  ob::ScopedState<ElevationStateSpace> start(planner.space()), goal(planner.space()), s(planner.space());
  start->setXYZYaw(q.start.pose[0], q.start.pose[1], q.start.pose[2], q.start.pose[3]);
  goal->setXYZYaw(q.goal.pose[0], q.goal.pose[1], q.goal.pose[2], q.goal.pose[3]);
  const ob::Cost bound(planner.space()->distance(start.get(), goal.get()));
  const ob::Cost none(std::numeric_limits<double>::infinity());
  const auto between = [&](bool with_bound) {
    int n = 0;
    for (int k = 0; k < 2000; ++k) {  // about 140 in the band: a failure by chance is below 1e-9
      EXPECT_TRUE(with_bound ? informed->sampleUniform(s.get(), bound, none) : informed->sampleUniform(s.get(), none));
      n += std::abs(s->getX()) < 14.0 && std::abs(s->getY()) < 2.0;
    }
    return n;
  };
  const int plain = between(false), bounded = between(true);
  EXPECT_GT(plain, 70) << "the band is about 7 % of the flat scene";
  EXPECT_GT(bounded, plain / 2) << "with BIT*'s lower bound: " << bounded << ", without: " << plain;
}

}  // namespace
}  // namespace surfel_nav
