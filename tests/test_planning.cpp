// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Planning on the synthetic scenes: solved or refused as physics says, paths on the surface, overlaps both
// ways, SCOO against length, Dubins curvature, every planner, and the awkward queries.
#include <gtest/gtest.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string>

#include "surfel_nav/map/traversability.hpp"
#include "surfel_nav/ompl/elevation_state_space.hpp"
#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/scenes/scenes.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

// OMPL's generators are seeded from one fixed seed (set before any RNG exists), so a run is repeatable and a
// failure can be reproduced.
const bool kSeeded = [] {
  ompl::RNG::setSeed(20261213);
  return true;
}();

using test::sceneMap;

const SceneQuery& query(const std::string& scene, const std::string& name) {
  static std::map<std::string, Scene> scenes;
  auto it = scenes.find(scene);
  if (it == scenes.end()) it = scenes.emplace(scene, makeScene(scene)).first;
  for (const auto& q : it->second.queries)
    if (q.name == name) return q;
  throw std::runtime_error("no query " + name + " in scene " + scene);
}

/// Every state of the path lies in the occupancy volume of a traversable surfel, consecutive states are
/// at most 0.25 m apart, and the ends are the snapped start and goal.
void expectOnSurface(const SurfelPlanner& planner, const PlanResult& r) {
  ASSERT_GE(r.states.size(), 2u);
  const Traversability& trav = planner.traversability();
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const Eigen::Vector3d p = r.states[k].head<3>();
    const SurfacePoint occ = trav.occupant(p);
    ASSERT_TRUE(occ) << "state " << k << " off the surface: " << p.transpose();
    ASSERT_TRUE(trav.traversable(occ.surfel)) << "state " << k << " on non-traversable ground";
    if (k > 0) {
      ASSERT_LE((r.states[k].head<3>() - r.states[k - 1].head<3>()).norm(), 0.25) << k;
    }
  }
  EXPECT_NEAR((r.states.front().head<3>() - r.start.pose.head<3>()).norm(), 0.0, 1e-9);
}

PlanResult planQuery(const std::string& scene, const SceneQuery& q, RobotModel robot = {}, PlannerOptions opt = {}) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  SurfelPlanner planner(sceneMap(scene), robot, opt);
  PlanResult r = planner.plan(q.start, q.goal);
  if (r.exact) expectOnSurface(planner, r);
  return r;
}

struct SceneCase {
  std::string scene, query;
  bool expect_exact;
  double height_m;  // robot height with the body check on; 0: no body check
};

class SceneQueries : public ::testing::TestWithParam<SceneCase> {};

TEST_P(SceneQueries, SolvedOrRefusedAsPhysicsSays) {
  const SceneCase c = GetParam();
  const SceneQuery& q = query(c.scene, c.query);
  RobotModel robot;
  if (c.height_m > 0) {
    robot.check_body = true;
    robot.height_m = c.height_m;
  }
  PlannerOptions opt;
  opt.planner = "RRTConnect";
  opt.time_s = c.expect_exact ? 20.0 : 3.0;
  try {
    const PlanResult r = planQuery(c.scene, q, robot, opt);
    EXPECT_EQ(r.exact, c.expect_exact) << c.scene << "/" << c.query << ": " << q.why << " (" << r.message << ")";
  } catch (const PlanningError& e) {
    // A tall robot cannot even stand at a start or goal under a low deck: refused up front, saying why (the
    // ground there has no headroom for it).
    EXPECT_FALSE(c.expect_exact) << e.what();
    EXPECT_NE(std::string(e.what()).find("no headroom"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SceneQueries,
    ::testing::Values(
        SceneCase{"flat", "across", true, 0}, SceneCase{"ramp_gentle", "ground_to_plateau", true, 0},
        SceneCase{"ramp_steep", "ground_to_plateau", false, 0}, SceneCase{"hills", "southwest_to_northeast", true, 0},
        SceneCase{"pit", "ramp_to_floor", true, 0}, SceneCase{"pit", "far_side_to_floor", true, 0},
        SceneCase{"bridge", "under_bridge_to_deck", true, 0}, SceneCase{"bridge", "under_bridge_across", true, 0},
        SceneCase{"bridge", "ramp_foot_to_ramp_foot", true, 0}, SceneCase{"pier", "shore_to_pier_end", true, 0},
        SceneCase{"pier", "beach_under_pier", true, 0.5}, SceneCase{"pier", "beach_under_pier", false, 1.0},
        SceneCase{"tunnel", "through_tunnel", true, 0.5}, SceneCase{"tunnel", "through_tunnel", false, 1.0},
        SceneCase{"rough_patch", "across_patch", true, 0}, SceneCase{"rocks", "through_rock_field", true, 0}),
    [](const auto& info) {
      return info.param.scene + "_" + info.param.query +
             (info.param.height_m > 0 ? "_h" + std::to_string(static_cast<int>(info.param.height_m * 10)) : "");
    });

TEST(Planning, BridgePathsUseBothLayersInBothDirections) {
  const SceneQuery& q = query("bridge", "under_bridge_to_deck");
  const auto map = sceneMap("bridge");
  for (const bool reverse : {false, true}) {
    SurfelPlanner planner(map, RobotModel{}, PlannerOptions{});
    const PlanResult r = reverse ? planner.plan(q.goal, q.start) : planner.plan(q.start, q.goal);
    ASSERT_TRUE(r.exact) << r.message;
    expectOnSurface(planner, r);
    // The path starts under the deck and ends on top of it: both layers over the same x, y are used.
    const Eigen::Vector3d lo = reverse ? r.states.back().head<3>() : r.states.front().head<3>();
    const Eigen::Vector3d hi = reverse ? r.states.front().head<3>() : r.states.back().head<3>();
    EXPECT_LT(lo.z(), 1.0);
    EXPECT_GT(hi.z(), 4.5);
    EXPECT_GE(map->layersAt(lo.x(), lo.y()).size(), 2u);  // road, deck (and the deck's underside)
  }
  // Across under the bridge: the path must pass below the deck.
  const SceneQuery& across = query("bridge", "under_bridge_across");
  SurfelPlanner planner(map, RobotModel{}, PlannerOptions{});
  const PlanResult r = planner.plan(across.start, across.goal);
  ASSERT_TRUE(r.exact) << r.message;
  bool under = false;
  for (const auto& s : r.states)
    under |= std::abs(s.y()) < 2.0 && s.z() < 1.0 && map->layersAt(s.x(), s.y()).size() >= 2;
  EXPECT_TRUE(under);
}

TEST(Planning, CostObjectiveAvoidsTheRoughPatchAtSimilarLength) {
  const SceneQuery& q = query("rough_patch", "across_patch");
  PlannerOptions length, cost;
  length.planner = cost.planner = "PRMstar";
  length.time_s = cost.time_s = 8.0;
  cost.objective = ObjectiveKind::Cost;
  const PlanResult a = planQuery("rough_patch", q, RobotModel{}, length);
  const PlanResult b = planQuery("rough_patch", q, RobotModel{}, cost);
  ASSERT_TRUE(a.exact && b.exact);
  EXPECT_LT(b.cost, 0.8 * a.cost) << "length-path cost " << a.cost << " vs SCOO " << b.cost;
  EXPECT_LT(b.length_m, 1.5 * a.length_m) << a.length_m << " vs " << b.length_m;
}

TEST(Planning, DubinsPathsRespectTheTurningRadius) {
  RobotModel robot;
  robot.motion_model = MotionModel::Dubins;
  robot.turning_radius_m = 3.0;
  PlannerOptions opt;
  opt.time_s = 5.0;
  const SceneQuery& q = query("flat", "across");
  SurfelPlanner planner(sceneMap("flat"), robot, opt);
  Eigen::Vector4d goal = q.goal;
  goal[3] = M_PI / 2;  // arrive heading north: forces turns
  const PlanResult r = planner.plan(q.start, goal);
  ASSERT_TRUE(r.exact) << r.message;
  expectOnSurface(planner, r);
  for (std::size_t k = 1; k < r.states.size(); ++k) {
    const double ds = (r.states[k].head<2>() - r.states[k - 1].head<2>()).norm();
    double dyaw = std::remainder(r.states[k][3] - r.states[k - 1][3], 2 * M_PI);
    if (ds > 1e-6) {
      ASSERT_LE(std::abs(dyaw) / ds, 1.0 / robot.turning_radius_m * 1.02 + 1e-3) << k;
    }
  }
}

class EveryPlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPlanner, SolvesTheFlatScene) {
  PlannerOptions opt;
  opt.planner = GetParam();
  opt.time_s = 2.0;
  const SceneQuery& q = query("flat", "across");
  const PlanResult r = planQuery("flat", q, RobotModel{}, opt);
  EXPECT_TRUE(r.exact) << GetParam() << ": " << r.message;
  EXPECT_LT(r.length_m, 1.6 * (q.goal.head<2>() - q.start.head<2>()).norm());
}

INSTANTIATE_TEST_SUITE_P(Planners, EveryPlanner, ::testing::ValuesIn(plannerNames()));

TEST(Planning, AwkwardQueriesGiveClearResults) {
  const auto map = sceneMap("ramp_steep");
  SurfelPlanner planner(map, RobotModel{}, PlannerOptions{});
  const SceneQuery& q = query("ramp_steep", "ground_to_plateau");
  // Off the map, and floating high above it.
  test::expectThrowsWith<PlanningError>("a start off the map",
                                        [&] {
                                          planner.plan({500, 500, 0, 0}, q.goal);
                                        },
                                        {"start", "nearest traversable surface is"});
  EXPECT_THROW(planner.plan(q.start, {q.goal[0], q.goal[1], q.goal[2] + 30.0, 0}), PlanningError);
  // On the steep ramp itself: the error names the failed critic.
  try {
    planner.plan({8.0, 0.0, std::tan(test::rad(30)) * 8.0, 0.0}, q.goal);
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find("tilt"), std::string::npos) << e.what();
  }
  // Start equal to goal: solved exactly at once.
  const PlanResult same = planner.plan(q.start, q.start);
  EXPECT_TRUE(same.exact);
  EXPECT_LT(same.length_m, 0.2);
  // Unreachable goal (the plateau above the steep ramp): no exact solution, no crash.
  PlannerOptions quick;
  quick.time_s = 1.0;
  SurfelPlanner quick_planner(map, RobotModel{}, quick);
  const PlanResult unreachable = quick_planner.plan(q.start, q.goal);
  EXPECT_FALSE(unreachable.exact);
  EXPECT_FALSE(unreachable.message.empty());
  // Zero time budget.
  PlannerOptions none;
  none.time_s = 0.0;
  SurfelPlanner zero(map, RobotModel{}, none);
  const PlanResult z = zero.plan(q.start, q.start);
  EXPECT_FALSE(z.solved);
  EXPECT_NE(z.message.find("zero time"), std::string::npos);
  // Bad options.
  PlannerOptions bad;
  bad.planner = "NoSuchPlanner";
  EXPECT_THROW(SurfelPlanner(map, RobotModel{}, bad), ParameterError);
  bad = {};
  bad.time_s = -1;
  EXPECT_THROW(SurfelPlanner(map, RobotModel{}, bad), ParameterError);
  RobotModel other;
  other.elevation_m = 0.5;
  EXPECT_THROW(SurfelPlanner(map, other, PlannerOptions{}), ParameterError);
}

// range_m = 0: the RRT family extends at most 20 d_s at once (OMPL's fifth of the extent where shorter), the
// other planners keep OMPL's choice; a range given is applied to every planner with a range.
TEST(Planning, TreePlannersExtendAtMostTwentyVoxelsByDefault) {
  const auto map = sceneMap("flat");
  const auto rangeOf = [&](const std::string& name, double range_m) {
    PlannerOptions opt;
    opt.planner = name;
    opt.range_m = range_m;
    SurfelPlanner planner(map, RobotModel{}, opt);
    const ompl::base::PlannerPtr p = allocatePlanner(planner.simpleSetup()->getSpaceInformation(), name);
    planner.configurePlanner(*p);
    std::string value;
    return p->params().getParam("range", value) ? std::stod(value) : -1.0;
  };
  const double voxel = map->params().sampling_voxel_m;
  const double extent = ElevationStateSpace(std::make_shared<Traversability>(map, RobotModel{})).getMaximumExtent();
  const double automatic = std::min(20.0 * voxel, 0.2 * extent);
  ASSERT_LT(20.0 * voxel, 0.2 * extent) << "the flat scene is larger than 20 m across";
  for (const char* rrt : {"RRTConnect", "RRTstar", "RRT", "InformedRRTstar"}) {
    EXPECT_NEAR(rangeOf(rrt, 0.0), automatic, 1e-6) << rrt;
    EXPECT_NEAR(rangeOf(rrt, 7.0), 7.0, 1e-6) << rrt;
  }
  EXPECT_NEAR(rangeOf("KPIECE1", 0.0), 0.0, 1e-9) << "not the RRT family: OMPL sets it up itself";
  EXPECT_NEAR(rangeOf("KPIECE1", 7.0), 7.0, 1e-6);
  EXPECT_LT(rangeOf("PRMstar", 0.0), 0.0) << "PRM* has no range";
}

// OMPL 1.5.2's BIT* segfaults now and then after pruning a vertex of its solution (OMPL #1317, #949): the
// planner is allocated without graph pruning.
TEST(Planning, BitStarRunsWithoutGraphPruning) {
  PlannerOptions opt;
  opt.planner = "BITstar";
  SurfelPlanner planner(sceneMap("flat"), RobotModel{}, opt);
  const ompl::base::SpaceInformationPtr& si = planner.simpleSetup()->getSpaceInformation();
  std::string value;
  ASSERT_TRUE(ompl::geometric::BITstar(si).params().getParam("use_graph_pruning", value));
  EXPECT_EQ(value, "1") << "OMPL's default";
  const ompl::base::PlannerPtr p = allocatePlanner(si, "BITstar");
  ASSERT_TRUE(p->params().getParam("use_graph_pruning", value));
  EXPECT_EQ(value, "0");
}

TEST(Planning, PrmStarReportsTheSolutionItHasBeforeItsRoadmapIsGrown) {
  // PRM checks for a solution from a second thread, every millisecond, under the graph lock its roadmap thread
  // holds while connecting each milestone; with instant surfel samples that thread took the lock back at once
  // and the check starved through the whole growth phase (0.4 s). Here start and goal see each other across
  // flat ground, so PRM* joins them with its first edges: it must stop there, not hundreds of milestones later.
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  PlannerOptions opt;
  opt.planner = "PRMstar";
  SurfelPlanner planner(sceneMap("flat"), RobotModel{}, opt);
  for (int run = 0; run < 5; ++run) {
    const PreparedQuery q = planner.prepare({-8.0, -1.0 + run, 0.2, 0.0}, {8.0, 1.0 - run, 0.2, 0.0});
    ASSERT_TRUE(q.reachable) << q.message;
    const std::shared_ptr<ompl::geometric::SimpleSetup>& ss = planner.simpleSetup();
    const auto prm = std::make_shared<ompl::geometric::PRMstar>(ss->getSpaceInformation());
    ss->setPlanner(prm);
    ss->setup();
    ss->getOptimizationObjective()->setCostThreshold(ompl::base::Cost(std::numeric_limits<double>::infinity()));
    ASSERT_EQ(ss->solve(10.0), ompl::base::PlannerStatus::EXACT_SOLUTION);
    // 3-5 milestones measured; starved, the check mostly saw the solution with 130-410 (and 3 in 2 runs of 15).
    EXPECT_LT(prm->milestoneCount(), 50u) << "run " << run;
    ss->clear();
  }
}

TEST(Planning, ThreadedPlannersRunOnTheSameMap) {
  // PRM* grows its roadmap in a second thread; AnytimePathShortening runs planners in parallel threads.
  const SceneQuery& q = query("hills", "southwest_to_northeast");
  for (const char* name : {"PRMstar", "AnytimePathShortening"}) {
    PlannerOptions opt;
    opt.planner = name;
    opt.time_s = 4.0;
    const PlanResult r = planQuery("hills", q, RobotModel{}, opt);
    EXPECT_TRUE(r.exact) << name << ": " << r.message;
  }
}

}  // namespace
}  // namespace surfel_nav
