// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Approximate solutions always begin at the start: every planner on an unsolvable scene query, RRTConnect's
// goal-tree approximate solution (OMPL 1.5.2), and the first row of surfel_nav_plan's path.csv.
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/scenes/scenes.hpp"
#include "tool_run.hpp"

#ifdef SURFEL_NAV_PLAN_TOOL
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#endif

namespace surfel_nav {
namespace {

const bool kSeeded = [] {
  ompl::RNG::setSeed(20260317);
  return true;
}();

constexpr double kTol = 1e-6;

// ramp_steep: the plateau is reached only by a 30 deg ramp, over the default robot's 20 deg tilt limit.
constexpr const char* kScene = "ramp_steep";
constexpr const char* kQuery = "ground_to_plateau";

const Scene& scene() {
  static const Scene s = makeScene(kScene);
  return s;
}

const SceneQuery& unsolvableQuery() {
  for (const auto& q : scene().queries)
    if (q.name == kQuery) return q;
  throw std::runtime_error(std::string("no query ") + kQuery + " in scene " + kScene);
}

std::shared_ptr<const SurfelMap> sceneMap() {
  static std::mutex mutex;
  static std::shared_ptr<const SurfelMap> map;
  std::lock_guard<std::mutex> lock(mutex);
  if (!map) map = std::make_shared<const SurfelMap>(SurfelMap::build(scene().points));
  return map;
}

double yawGap(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

/// The contract of PlanResult::states on an unsolvable query: nothing, or a path from the snapped start.
void expectStartsAtTheStart(const PlanResult& r, const std::string& who) {
  EXPECT_FALSE(r.exact) << who;
  if (!r.solved) {
    EXPECT_TRUE(r.states.empty()) << who << ": " << r.states.size() << " states but not solved";
    EXPECT_FALSE(r.message.empty()) << who;
    return;
  }
  ASSERT_GE(r.states.size(), 2u) << who;
  const Eigen::Vector4d& first = r.states.front();
  EXPECT_LT((first.head<3>() - r.start.pose.head<3>()).norm(), kTol)
      << who << ": the path begins at " << first.head<3>().transpose() << ", not at the start "
      << r.start.pose.head<3>().transpose() << " (goal " << r.goal.pose.head<3>().transpose() << ")";
  EXPECT_LT(yawGap(first[3], r.start.pose[3]), kTol) << who;
  EXPECT_GT((first.head<3>() - r.goal.pose.head<3>()).norm(), 1.0) << who << ": the path begins at the goal";
  // The reported gap is the one of the path returned, and it is no worse than staying at the start.
  EXPECT_NEAR(r.goal_gap_m, (r.states.back().head<3>() - r.goal.pose.head<3>()).norm(), 1e-9) << who;
  EXPECT_LT(r.goal_gap_m, (r.start.pose.head<3>() - r.goal.pose.head<3>()).norm()) << who;
  EXPECT_NE(r.message.find(std::to_string(r.goal_gap_m)), std::string::npos) << who << ": " << r.message;
}

class EveryPlannerUnsolvable : public ::testing::TestWithParam<std::tuple<std::string, MotionModel>> {};

TEST_P(EveryPlannerUnsolvable, ReturnsNothingOrAPathFromTheStart) {
  const auto& [name, model] = GetParam();
  const std::string who = name + "/" + toString(model);
  const SceneQuery& q = unsolvableQuery();
  ASSERT_FALSE(q.solvable) << q.why;
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  RobotModel robot;
  robot.motion_model = model;
  PlannerOptions opt;
  opt.planner = name;
  opt.time_s = 0.3;
  SurfelPlanner planner(sceneMap(), robot, opt);
  const PlanResult r = planner.plan(q.start, q.goal);
  expectStartsAtTheStart(r, who);
  RecordProperty("outcome", r.solved ? "approximate, gap " + std::to_string(r.goal_gap_m) + " m" : r.message);
  // OMPL's problem definition holds the same path (simpleSetup() users see what PlanResult reports).
  const auto& pdef = planner.simpleSetup()->getProblemDefinition();
  EXPECT_EQ(pdef->hasSolution(), r.solved) << who;
  if (r.solved && pdef->hasSolution()) {
    const auto& path = static_cast<const ompl::geometric::PathGeometric&>(*pdef->getSolutionPath());
    const auto* s0 = path.getState(0)->as<ElevationStateSpace::StateType>();
    EXPECT_LT((Eigen::Vector3d(s0->getX(), s0->getY(), s0->getZ()) - r.start.pose.head<3>()).norm(), kTol) << who;
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, EveryPlannerUnsolvable,
                         ::testing::Combine(::testing::ValuesIn(plannerNames()),
                                            ::testing::Values(MotionModel::SE2, MotionModel::Dubins)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + toString(std::get<1>(info.param));
                         });

// OMPL 1.5.2's RRTConnect keeps as its approximate solution the motion last added by the connect step, which
// after extending the start tree is a goal-tree motion: the "approximate path" ran from the goal into the goal
// tree. plan() must return the start tree's node nearest the goal instead, reached from the start.
TEST(RRTConnectApproximate, IsTheStartTreeNodeNearestTheGoal) {
  const SceneQuery& q = unsolvableQuery();
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  for (int attempt = 0; attempt < 3; ++attempt) {
    PlannerOptions opt;
    opt.planner = "RRTConnect";
    opt.time_s = 0.5;
    opt.refuse_unreachable = false;  // plan, so that there are trees (the query is answered unreachable otherwise)
    SurfelPlanner planner(sceneMap(), RobotModel{}, opt);
    const PlanResult r = planner.plan(q.start, q.goal);
    const std::string who = "attempt " + std::to_string(attempt);
    expectStartsAtTheStart(r, who);

    // The trees RRTConnect grew: tag 1 is the start tree, tag 2 the goal tree (RRTConnect::getPlannerData).
    ompl::base::PlannerData data(planner.simpleSetup()->getSpaceInformation());
    planner.simpleSetup()->getPlannerData(data);
    double best_start = std::numeric_limits<double>::infinity(), best_goal = best_start;
    Eigen::Vector3d nearest = Eigen::Vector3d::Constant(std::nan(""));
    for (unsigned int i = 0; i < data.numVertices(); ++i) {
      const auto* s = data.getVertex(i).getState()->as<ElevationStateSpace::StateType>();
      const Eigen::Vector3d p(s->getX(), s->getY(), s->getZ());
      const double d = (p - r.goal.pose.head<3>()).norm();
      if (data.getVertex(i).getTag() == 1 && d < best_start) {
        best_start = d;
        nearest = p;
      }
      if (data.getVertex(i).getTag() == 2 && !data.isGoalVertex(i)) best_goal = std::min(best_goal, d);
    }
    ASSERT_TRUE(std::isfinite(best_start)) << who << ": no start tree";
    // The case of the bug report: the goal tree grew from the goal (its root) to nodes nearer the goal than
    // any start-tree node, which OMPL 1.5.2 could pick as its approximate solution.
    EXPECT_LT(best_goal, best_start) << who;
    if (r.solved) {
      EXPECT_LT((r.states.back().head<3>() - nearest).norm(), kTol)
          << who << ": ends at " << r.states.back().head<3>().transpose() << ", the start tree's best is "
          << nearest.transpose();
      EXPECT_NEAR(r.goal_gap_m, best_start, kTol) << who;
    } else {
      // Only when no start-tree node is nearer the goal than the start itself.
      EXPECT_NEAR(best_start, (r.start.pose.head<3>() - r.goal.pose.head<3>()).norm(), kTol)
          << who << ": " << r.message;
    }
  }
}

#ifdef SURFEL_NAV_PLAN_TOOL
namespace fs = std::filesystem;

using test::readFile;

/// Runs a tool; stdout and stderr go to `log`.out and `log`.err. Returns the exit status.
int run(const std::string& tool, const std::vector<std::string>& args, const fs::path& log) {
  return test::runTool(tool, args, log).code;
}

TEST(PlanToolApproximate, PathCsvBeginsAtTheStart) {
  const fs::path dir = fs::path(SURFEL_NAV_APPROX_WORK_DIR) / "PathCsvBeginsAtTheStart";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cloud = (dir / "steep.pcd").string(), map_dir = (dir / "map").string();
  ASSERT_EQ(run(SURFEL_NAV_SCENE_TOOL, {"--scene", kScene, "--out", cloud}, dir / "scene"), 0)
      << readFile(dir / "scene.err");
  ASSERT_EQ(run(SURFEL_NAV_MAP_TOOL, {"--cloud", cloud, "--out", map_dir, "--image-size", "200"}, dir / "map"), 0)
      << readFile(dir / "map.err");
  const SceneQuery& q = unsolvableQuery();
  auto pose = [](const Eigen::Vector4d& p) {
    std::ostringstream o;
    o.precision(9);
    o << p[0] << "," << p[1] << "," << p[2] << "," << p[3];
    return o.str();
  };
  for (const std::string seed : {"1", "2", "3"}) {
    const fs::path out = dir / ("plan" + seed);
    const int code = run(SURFEL_NAV_PLAN_TOOL,
                         {"--map", (fs::path(map_dir) / "map.surfels").string(), "--start", pose(q.start), "--goal",
                          pose(q.goal), "--time", "0.5", "--seed", seed, "--out", out.string(), "--image-size", "200"},
                         dir / ("plan" + seed));
    ASSERT_TRUE(code == 1 || code == 2) << "exit " << code << ": " << readFile(dir / ("plan" + seed + ".err"));
    const nlohmann::json s = nlohmann::json::parse(readFile(out / "summary.json"));
    EXPECT_EQ(s["solved"].get<bool>(), code == 2);
    if (code != 2) {
      EXPECT_FALSE(fs::exists(out / "path.csv")) << seed;
      continue;
    }
    std::istringstream csv(readFile(out / "path.csv"));
    std::string header, first, line, last;
    std::getline(csv, header);
    std::getline(csv, first);
    last = first;
    while (std::getline(csv, line))
      if (!line.empty()) last = line;
    ASSERT_EQ(header, "x,y,z,yaw");
    auto parse = [](const std::string& row) {
      Eigen::Vector4d v;
      char c1 = 0, c2 = 0, c3 = 0;
      std::istringstream r(row);
      r >> v[0] >> c1 >> v[1] >> c2 >> v[2] >> c3 >> v[3];
      EXPECT_TRUE(r && c1 == ',' && c2 == ',' && c3 == ',') << row;
      return v;
    };
    const Eigen::Vector4d a = parse(first), b = parse(last);
    const auto& st = s["start_snapped"];
    const auto& gl = s["goal_snapped"];
    const Eigen::Vector3d start(st["x"].get<double>(), st["y"].get<double>(), st["z"].get<double>());
    const Eigen::Vector3d goal(gl["x"].get<double>(), gl["y"].get<double>(), gl["z"].get<double>());
    // summary.json rounds to 4 decimals, path.csv to 6.
    EXPECT_LT((a.head<3>() - start).norm(), 1e-3)
        << "seed " << seed << ": path.csv begins at " << first << ", start " << start.transpose();
    EXPECT_GT((a.head<3>() - goal).norm(), 1.0) << "seed " << seed << ": path.csv begins at the goal " << first;
    EXPECT_NEAR(s["goal_gap_m"].get<double>(), (b.head<3>() - goal).norm(), 1e-3) << "seed " << seed;
  }
}
#endif

}  // namespace
}  // namespace surfel_nav
