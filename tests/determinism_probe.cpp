// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Helper of test_determinism: one fresh process per run, so that ompl::RNG::setSeed() comes before any OMPL
// generator exists (OMPL seeds every RNG from one process-wide seed generator, fixed by the first RNG).
//
//   determinism_probe OUT THREADS [DX DY DZ]
//
// Builds the map of a deterministic hilly cloud (shifted by DX, DY, DZ) with THREADS OpenMP threads, saves it
// to OUT.surfels, and writes the paths of three seeded plans to OUT.<name>.path, one state a line in
// hexadecimal floating point (x y z yaw, exact): RRTConnect through SurfelPlanner::plan (it stops at its
// first solution) without and with simplification, and RRT* driven for a fixed number of iterations (an
// anytime planner is only deterministic when it stops after a count, not a time). PRM* is not used: it grows
// its roadmap in a second thread, so its result depends on thread timing even with a fixed seed.
#include <ompl/base/ScopedState.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "surfel_nav/surfel_nav.hpp"
#include "test_util.hpp"

namespace {

namespace ob = ompl::base;
using surfel_nav::PlannerOptions;
using surfel_nav::SurfelPlanner;

void writePath(const std::string& file, const std::vector<Eigen::Vector4d>& states) {
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) {
    std::perror(file.c_str());
    std::exit(2);
  }
  for (const auto& s : states) std::fprintf(f, "%a %a %a %a\n", s[0], s[1], s[2], s[3]);
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  ompl::RNG::setSeed(20260613);  // first: before any OMPL RNG is constructed
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  if (argc != 3 && argc != 6) {
    std::fprintf(stderr, "usage: %s OUT THREADS [DX DY DZ]\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  const Eigen::Vector3d offset =
      argc == 6 ? Eigen::Vector3d(std::atof(argv[3]), std::atof(argv[4]), std::atof(argv[5])) : Eigen::Vector3d::Zero();
  try {
    auto pts = surfel_nav::test::heightField(
        -12, 12, -12, 12, 0.1, [](double x, double y) { return 0.8 * std::sin(x / 3.0) * std::cos(y / 4.0); }, 0.01,
        11);
    for (auto& p : pts) p += offset;
    surfel_nav::SurfelMapParams params;
    params.num_threads = std::atoi(argv[2]);
    const auto map = std::make_shared<const surfel_nav::SurfelMap>(surfel_nav::SurfelMap::build(pts, params));
    saveMap(*map, out + ".surfels");

    const Eigen::Vector4d start(-9.0 + offset.x(), -9.0 + offset.y(), 0.2 + offset.z(), 0.3);
    const Eigen::Vector4d goal(9.0 + offset.x(), 8.0 + offset.y(), 0.2 + offset.z(), 2.0);
    PlannerOptions opt;
    opt.planner = "RRTConnect";
    opt.time_s = 60.0;  // a bound only: RRTConnect returns at its first solution
    opt.simplify = false;
    {
      SurfelPlanner planner(map, surfel_nav::RobotModel{}, opt);
      const auto r = planner.plan(start, goal);
      if (!r.exact) throw std::runtime_error("RRTConnect: " + r.message);
      writePath(out + ".rrtconnect.path", r.states);
    }
    opt.simplify = true;
    {
      SurfelPlanner planner(map, surfel_nav::RobotModel{}, opt);
      const auto r = planner.plan(start, goal);
      if (!r.exact) throw std::runtime_error("RRTConnect, simplified: " + r.message);
      writePath(out + ".rrtconnect_simplified.path", r.states);
    }
    {
      SurfelPlanner planner(map, surfel_nav::RobotModel{}, PlannerOptions{});
      const auto s = planner.snap(start, "start"), g = planner.snap(goal, "goal");
      const auto& ss = planner.simpleSetup();
      ob::ScopedState<surfel_nav::ElevationStateSpace> a(planner.space()), b(planner.space());
      a->setXYZYaw(s.pose[0], s.pose[1], s.pose[2], s.pose[3]);
      b->setXYZYaw(g.pose[0], g.pose[1], g.pose[2], g.pose[3]);
      ss->setStartAndGoalStates(a, b, 0.2);
      ss->setPlanner(surfel_nav::allocatePlanner(ss->getSpaceInformation(), "RRTstar"));
      ss->setup();
      ob::IterationTerminationCondition iterations(1500);
      const ob::PlannerStatus status = ss->solve(iterations);
      if (status != ob::PlannerStatus::EXACT_SOLUTION) throw std::runtime_error("RRTstar: " + status.asString());
      std::vector<Eigen::Vector4d> states;
      for (const ob::State* st : ss->getSolutionPath().getStates()) {
        const auto* e = st->as<surfel_nav::ElevationStateSpace::StateType>();
        states.emplace_back(e->getX(), e->getY(), e->getZ(), e->getYaw());
      }
      writePath(out + ".rrtstar.path", states);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "determinism_probe: %s\n", e.what());
    return 1;
  }
  return 0;
}
