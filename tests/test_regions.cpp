// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Connected regions and the motion rule agree (Traversability::regions, SurfelMotionValidator): on every scene
// a tree grown by OMPL's RRT, every edge a motion the validator accepted, never leaves the start's region, and
// every solvable scene query has its start and goal in one region. Unreachable goals are refused at once with the
// nearest reachable surface; a kerb the motions cannot climb splits a region that the old proximity rule joined.
// Sampling is restricted to the shared region by default; RRT* reaches a dead end with the route guide; Dubins
// and Reeds-Shepp goals honour a heading tolerance.
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/scenes/scenes.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

constexpr double kPi = 3.14159265358979323846;

const bool kQuiet = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  return true;
}();

using test::sceneMap;

/// The robot the scene's queries are built for (the body check where a ceiling is the point).
RobotModel sceneRobot(const std::string& name) {
  RobotModel robot;
  if (name == "tunnel" || name == "pier") {
    robot.check_body = true;
    robot.height_m = 0.5;
  }
  return robot;
}

bool shareRegion(const Traversability& trav, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const auto ra = trav.regionsAt(a), rb = trav.regionsAt(b);
  for (std::int32_t r : ra)
    if (std::find(rb.begin(), rb.end(), r) != rb.end()) return true;
  return false;
}

class EveryScene : public ::testing::TestWithParam<std::string> {};

/// RRT iterations per scene query in MotionsTheValidatorAcceptsStayInTheirRegion.
constexpr std::size_t kTreeIterations = 1000;

TEST_P(EveryScene, MotionsTheValidatorAcceptsStayInTheirRegion) {
  const std::string name = GetParam();
  const Scene scene = makeScene(name);
  ompl::RNG::setSeed(11);
  PlannerOptions opt;
  opt.restrict_to_start_region = false;  // let the tree try every surfel
  opt.refuse_unreachable = false;
  SurfelPlanner planner(sceneMap(name), sceneRobot(name), opt);
  const Traversability& trav = planner.traversability();
  const auto& regions = trav.regions();
  std::size_t vertices = 0;
  for (const SceneQuery& q : scene.queries) {
    SnappedPose start;
    try {
      start = planner.snap(q.start, "start");
    } catch (const PlanningError&) {
      continue;  // a start the robot cannot stand on (the scenes' refusals)
    }
    const std::vector<std::int32_t> start_regions = trav.regionsAt(start.pose.head<3>());
    ASSERT_FALSE(start_regions.empty()) << name << "/" << q.name;
    // Grow an RRT from the start with a goal it cannot reach (off the map): all its edges are validated motions.
    auto& ss = *planner.simpleSetup();
    ss.clear();
    ss.getProblemDefinition()->clearStartStates();
    ob::ScopedState<ElevationStateSpace> s(planner.space()), g(planner.space());
    s->setXYZYaw(start.pose[0], start.pose[1], start.pose[2], start.pose[3]);
    g->setXYZYaw(1e4, 1e4, 0.0, 0.0);
    ss.setStartAndGoalStates(s, g, 0.1);
    auto rrt = std::make_shared<og::RRT>(ss.getSpaceInformation());
    rrt->setRange(3.0);
    ss.setPlanner(rrt);
    ss.setup();
    // A fixed number of iterations, not a time budget: the tree is the same under a sanitizer or on a busy
    // machine (a 0.3 s budget left 43 vertices on the tunnel under ASan). The timed bound only guards a hang.
    std::size_t iterations = 0;
    ss.solve(ob::plannerOrTerminationCondition(
        ob::PlannerTerminationCondition([&iterations] { return ++iterations > kTreeIterations; }),
        ob::timedPlannerTerminationCondition(120.0)));
    ob::PlannerData data(ss.getSpaceInformation());
    rrt->getPlannerData(data);
    for (unsigned int v = 0; v < data.numVertices(); ++v) {
      const auto* st = data.getVertex(v).getState()->as<ElevationStateSpace::StateType>();
      const SurfacePoint occ = trav.occupant(st->position());
      ASSERT_TRUE(occ && trav.traversable(occ.surfel)) << name;
      // Each vertex's own surfel is in a region the start drives into.
      EXPECT_NE(std::find(start_regions.begin(), start_regions.end(), regions[occ.surfel]), start_regions.end())
          << name << "/" << q.name << ": a tree vertex at " << st->position().transpose()
          << " reached by validated motions is in region " << regions[occ.surfel];
      ++vertices;
    }
  }
  EXPECT_GT(vertices, 50u) << name << ": the trees must have grown to test anything";
  RecordProperty("tree_vertices", static_cast<int>(vertices));
}

TEST_P(EveryScene, SolvableQueriesShareARegion) {
  const std::string name = GetParam();
  SurfelPlanner planner(sceneMap(name), sceneRobot(name), PlannerOptions{});
  for (const SceneQuery& q : makeScene(name).queries) {
    if (!q.solvable) continue;
    const PreparedQuery p = planner.prepare(q.start, q.goal);
    EXPECT_TRUE(p.reachable) << name << "/" << q.name << ": " << p.message;
    EXPECT_TRUE(shareRegion(planner.traversability(), p.start.pose.head<3>(), p.goal.pose.head<3>()))
        << name << "/" << q.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene, ::testing::ValuesIn(sceneNames()),
                         [](const auto& info) { return info.param; });

/// Flat ground 24 m x 16 m with a raised island (x in [2, 8], |y| <= 3) behind a 14 cm kerb on every side;
/// `ramp`: a dropped kerb, a 1.5 m wide 1:8 ramp up the island's west side.
constexpr double kKerb = 0.14;
std::shared_ptr<const SurfelMap> kerbIsland(bool ramp, std::uint64_t noise_seed = 7) {
  const auto height = [&](double x, double y) {
    if (x >= 2.0 && x <= 8.0 && std::abs(y) <= 3.0) return kKerb;
    if (ramp && std::abs(y) <= 0.75 && x < 2.0 && x >= 2.0 - 8.0 * kKerb) return kKerb - (2.0 - x) / 8.0;
    return 0.0;
  };
  return std::make_shared<const SurfelMap>(
      SurfelMap::build(test::heightField(-12.0, 12.0, -8.0, 8.0, 0.05, height, 0.005, noise_seed)));
}

/// A small-wheeled robot (a delivery robot, a wheelchair): 4 cm steps.
RobotModel smallWheels() {
  RobotModel robot;
  robot.max_step_m = 0.04;
  return robot;
}

TEST(Regions, AKerbTheMotionsCannotClimbSplitsTheRegion) {
  const auto map = kerbIsland(false);
  SurfelPlanner planner(map, smallWheels(), PlannerOptions{});
  const Traversability& trav = planner.traversability();
  // Both sides of the kerb are traversable ground (a 14 cm step is within the critics' ranges) and 0.3 m apart,
  // which the old proximity rule joined (max_step + 1.5 d_s tan(max tilt) = 0.149 m >= 0.14 m) ...
  const SurfacePoint below = trav.snap({1.85, 0.0, 0.2}, 0.3), above = trav.snap({2.15, 0.0, 0.2 + kKerb}, 0.3);
  ASSERT_TRUE(below);
  ASSERT_TRUE(above);
  EXPECT_NEAR(above.position.z() - below.position.z(), kKerb, 0.04);
  // ... but the motion validator refuses the drive over it, and so the regions part there.
  EXPECT_GT(kKerb, trav.maxStepBetweenChecks());
  EXPECT_FALSE(shareRegion(trav, below.position, above.position));
  ob::ScopedState<ElevationStateSpace> a(planner.space()), b(planner.space());
  a->setXYZYaw(below.position.x(), 0.0, below.position.z(), 0.0);
  b->setXYZYaw(above.position.x(), 0.0, above.position.z(), 0.0);
  EXPECT_FALSE(planner.simpleSetup()->getSpaceInformation()->checkMotion(a.get(), b.get()));
  const PlanResult r = planner.plan({-8.0, 0.0, 0.2, 0.0}, {5.0, 0.0, 0.2 + kKerb, 0.0});
  EXPECT_TRUE(r.unreachable) << r.message;
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.time_s, 0.0) << "nothing planned";
  // The reachable ground nearest to the island's centre is on the road just outside its kerb, 3 m away.
  ASSERT_TRUE(std::isfinite(r.nearest_reachable_m));
  EXPECT_GT(r.nearest_reachable_m, 2.9);
  EXPECT_LT(r.nearest_reachable_m, 3.4);
  EXPECT_LT(r.nearest_reachable.z(), 0.25) << "on the road, not on the island";
  // With the check off, the planner searches and ends short.
  PlannerOptions search;
  search.refuse_unreachable = false;
  search.time_s = 0.5;
  SurfelPlanner searching(map, smallWheels(), search);
  const PlanResult s = searching.plan({-8.0, 0.0, 0.2, 0.0}, {5.0, 0.0, 0.2 + kKerb, 0.0});
  EXPECT_FALSE(s.unreachable);
  EXPECT_FALSE(s.exact) << "no motion climbs the kerb";
  EXPECT_NE(r.message.find("unreachable"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("nearest to the goal"), std::string::npos) << r.message;
}

TEST(Regions, TheKerbSplitsTheRegionWhateverTheScanNoise) {
  // The surfels astride the kerb must not chain into a ramp the regions join while the motion validator
  // refuses it (then plan() would search its whole budget instead of answering "unreachable"). Inlier-counting
  // RANSAC tilted ~75 of them across the step and joined the two sides in 5 of these 12 noise draws.
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const auto map = kerbIsland(false, seed);
    const Traversability trav(map, smallWheels());
    const SurfacePoint below = trav.snap({1.85, 0.0, 0.2}, 0.3), above = trav.snap({2.15, 0.0, 0.2 + kKerb}, 0.3);
    ASSERT_TRUE(below) << seed;
    ASSERT_TRUE(above) << seed;
    EXPECT_FALSE(shareRegion(trav, below.position, above.position)) << "noise seed " << seed;
  }
}

TEST(Regions, ADroppedKerbJoinsTheIslandAndThePlannerUsesIt) {
  const auto map = kerbIsland(true);
  PlannerOptions opt;
  opt.time_s = 10.0;
  SurfelPlanner planner(map, smallWheels(), opt);
  const PreparedQuery q = planner.prepare({-8.0, 0.0, 0.2, 0.0}, {5.0, 2.0, 0.2 + kKerb, 0.0});
  ASSERT_TRUE(q.reachable) << q.message;
  const PlanResult r = planner.plan({-8.0, 0.0, 0.2, 0.0}, {5.0, 2.0, 0.2 + kKerb, 0.0});
  ASSERT_TRUE(r.exact) << r.message;
  // The path climbs the ramp (|y| <= 0.75 at the kerb line x = 2), not the kerb.
  for (std::size_t k = 1; k < r.states.size(); ++k) {
    const Eigen::Vector4d& a = r.states[k - 1];
    const Eigen::Vector4d& b = r.states[k];
    if ((a.x() < 1.9) != (b.x() < 1.9)) {
      EXPECT_LE(std::abs(a.y()), 0.9) << "crosses the kerb line at y = " << a.y();
    }
  }
}

TEST(Regions, SamplingIsRestrictedToTheSharedRegionByDefault) {
  const auto map = kerbIsland(false);
  EXPECT_TRUE(PlannerOptions{}.restrict_to_start_region);
  EXPECT_TRUE(PlannerOptions{}.refuse_unreachable);
  SurfelPlanner planner(map, smallWheels(), PlannerOptions{});
  const Traversability& trav = planner.traversability();
  const PreparedQuery q = planner.prepare({-8.0, 0.0, 0.2, 0.0}, {-2.0, 5.0, 0.2, 0.0});
  ASSERT_TRUE(q.reachable);
  ASSERT_GE(q.region, 0);
  // Every state the space's sampler draws is on the road, none on the island.
  ob::StateSamplerPtr sampler = planner.space()->allocStateSampler();
  ob::ScopedState<ElevationStateSpace> st(planner.space());
  for (int k = 0; k < 2000; ++k) {
    sampler->sampleUniform(st.get());
    const SurfacePoint occ = trav.occupant(st->position());
    ASSERT_TRUE(occ);
    ASSERT_EQ(trav.regions()[occ.surfel], q.region) << st->position().transpose();
  }
  // Switched off, the island is sampled too.
  PlannerOptions all;
  all.restrict_to_start_region = false;
  SurfelPlanner unrestricted(map, smallWheels(), all);
  unrestricted.prepare({-8.0, 0.0, 0.2, 0.0}, {-2.0, 5.0, 0.2, 0.0});
  ob::StateSamplerPtr s2 = unrestricted.space()->allocStateSampler();
  int on_island = 0;
  for (int k = 0; k < 2000; ++k) {
    s2->sampleUniform(st.get());
    on_island += st->getZ() > 0.2 + 0.5 * kKerb;
  }
  EXPECT_GT(on_island, 20);
}

TEST(Regions, AnUnreachableSceneQueryIsRefusedWithoutPlanning) {
  PlannerOptions opt;
  opt.time_s = 30.0;
  SurfelPlanner planner(sceneMap("pockets"), RobotModel{}, opt);
  const SceneQuery q = makeScene("pockets").queries.at(2);
  ASSERT_EQ(q.name, "hall_to_closed_yard");
  const PlanResult r = planner.plan(q.start, q.goal);
  EXPECT_TRUE(r.unreachable) << r.message;
  EXPECT_EQ(r.time_s, 0.0);
  // The nearest reachable ground is outside yard B's walls: beyond the 0.2 m wall and the 0.6 m bands either side.
  EXPECT_GT(r.nearest_reachable_m, 2.0);
  EXPECT_LT(r.nearest_reachable_m, 5.0);
}

/// Flat ground with a strip of `width` metres scanned by no point (x in [0, width)), as between two rings of a
/// lidar scan: the occupancy volumes either side leave a seam between them.
std::shared_ptr<const SurfelMap> groundWithUnscannedStrip(double width) {
  auto pts = test::heightField(
      -4.0, 4.0, -3.0, 3.0, 0.05, [](double, double) { return 0.0; }, 0.005);
  pts.erase(
      std::remove_if(pts.begin(), pts.end(), [&](const Eigen::Vector3d& p) { return p.x() >= 0.0 && p.x() < width; }),
      pts.end());
  return std::make_shared<const SurfelMap>(SurfelMap::build(pts));
}

/// The longest stretch of the line y = 0, x in [-1, 1.5], whose terrain-following states are invalid [m].
double seamOnTheLine(const Traversability& trav) {
  double run = 0.0, longest = 0.0;
  for (double x = -1.0; x <= 1.5; x += 0.001) {
    const double z = trav.followSurface(x, 0.0, 0.2);
    run = trav.stateValidity({x, 0.0, z}, 0.0) ? 0.0 : run + 0.001;
    longest = std::max(longest, run);
  }
  return longest;
}

/// How many of 25 straight motions across the strip along y = 0, their starts shifted by 0 .. 0.048 m (a check's
/// spacing), the motion validator accepts.
int motionsAcross(const SurfelPlanner& planner, double width) {
  const Traversability& trav = planner.traversability();
  const auto si = planner.simpleSetup()->getSpaceInformation();
  int valid = 0;
  for (int k = 0; k < 25; ++k) {
    const double x0 = -1.0 + 0.05 * k / 25.0, x1 = x0 + 2.0 + width;
    ob::ScopedState<ElevationStateSpace> a(planner.space()), b(planner.space());
    a->setXYZYaw(x0, 0.0, trav.followSurface(x0, 0.0, 0.2), 0.0);
    b->setXYZYaw(x1, 0.0, trav.followSurface(x1, 0.0, 0.2), 0.0);
    EXPECT_TRUE(si->isValid(a.get()) && si->isValid(b.get()));
    valid += si->checkMotion(a.get(), b.get());
  }
  return valid;
}

/// A seam narrower than one check (motion_resolution_m, 5 cm) is crossed wherever the checked states fall, as
/// regions() joins the volumes either side; before, a motion crossed it only when no checked state fell in it
/// (8 of these 25 motions for the 0.30 m strip). A wider seam is crossed by none, and splits the region.
TEST(Regions, ASeamNarrowerThanOneCheckIsCrossedWhereverTheChecksFall) {
  const RobotModel robot;
  for (const double width : {0.30, 0.40}) {
    SurfelPlanner planner(groundWithUnscannedStrip(width), robot, PlannerOptions{});
    const Traversability& trav = planner.traversability();
    const double seam = seamOnTheLine(trav);
    const bool joined = trav.regionsAt({-0.5, 0.0, 0.2}) == trav.regionsAt({width + 0.5, 0.0, 0.2});
    if (width < 0.35) {
      ASSERT_GT(seam, 0.01) << "the strip leaves a seam";
      ASSERT_LT(seam, robot.motion_resolution_m);
      EXPECT_TRUE(joined);
      EXPECT_EQ(motionsAcross(planner, width), 25) << "seam " << seam << " m";
    } else {
      ASSERT_GT(seam, 2.0 * robot.motion_resolution_m);
      EXPECT_FALSE(joined);
      EXPECT_EQ(motionsAcross(planner, width), 0) << "seam " << seam << " m";
    }
  }
}

/// The lidar_scan scene's map as bench_planners builds it (automatic d_s 0.2 m, r_s 0.6 m), and the start and goal
/// of its hard problem scan_002.
std::shared_ptr<const SurfelMap> lidarScanAsBenchmarked() {
  static const auto map = [] {
    SurfelMapParams params = RobotModel{}.mapParams();
    params.sampling_voxel_m = 0.2;
    params.neighbor_radius_m = 0.6;
    return std::make_shared<const SurfelMap>(SurfelMap::build(makeScene("lidar_scan").points, params));
  }();
  return map;
}
const Eigen::Vector4d kScan002Start(3.9404067993164062, -4.54437255859375, 0.38463473320007324, -0.15963182682781696);
const Eigen::Vector4d kScan002Goal(-6.872829437255859, 9.241676330566406, -0.09998607635498047, -1.4455127272276025);

/// The lidar_scan scene (one 64-beam scan, rings of points): its hard problem scan_002 (benchmarks/results/hard/
/// problems_scan_lidar_scan.json) ends on a ring strip that runs beside the neighbouring one, 0.47 m apart,
/// with a seam of 6-7 cm between their volumes that regions() joins and no motion crosses; the strip itself is
/// reached 3 m back. The route guide's chain used to cross at the goal and its 3-D tube held the neighbouring
/// strip, so RRT* piled its tree up there and ended 0.50 m short in every run (and BIT* in most). Now the chain
/// goes round the seam (every step of it a valid motion), the tube leaves the neighbouring strip out, and RRT*
/// arrives (Scans.RrtStarReachesTheGoalBesideTheNeighbouringStrip).
TEST(Scans, TheRouteGuideGoesRoundASeamNoMotionCrosses) {
  const auto map = lidarScanAsBenchmarked();
  PlannerOptions opt;
  opt.planner = "RRTstar";
  SurfelPlanner planner(map, RobotModel{}, opt);
  const Traversability& trav = planner.traversability();
  const auto si = planner.simpleSetup()->getSpaceInformation();
  const PreparedQuery q = planner.prepare(kScan002Start, kScan002Goal);
  const SurfacePoint a = trav.occupant(q.start.pose.head<3>()), b = trav.occupant(q.goal.pose.head<3>());
  ASSERT_TRUE(a && b);
  const std::vector<std::uint32_t> chain = trav.route(a.surfel, b.surfel);
  ASSERT_GT(chain.size(), 2u);
  ob::ScopedState<ElevationStateSpace> from(planner.space()), to(planner.space());
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const Eigen::Vector3d p = map->elevatedPosition(chain[k - 1]), q = map->elevatedPosition(chain[k]);
    const double yaw = std::atan2(q.y() - p.y(), q.x() - p.x());
    from->setXYZYaw(p.x(), p.y(), p.z(), yaw);
    to->setXYZYaw(q.x(), q.y(), q.z(), yaw);
    EXPECT_TRUE(si->checkMotion(from.get(), to.get())) << "step " << k << " of the chain";
  }
  // Where the tree piled up: on the neighbouring strip, 0.5 m from the goal and 0.4 m from the chain's last
  // surfels, but no motion goes from there to the goal; the tube leaves it out.
  const SurfacePoint beside = trav.occupant({-6.64, 8.80, -0.10});
  ASSERT_TRUE(beside);
  double to_chain = 1e9;
  for (std::uint32_t i : chain) to_chain = std::min(to_chain, (map->elevatedPosition(i) - beside.position).norm());
  EXPECT_LT(to_chain, opt.guide_radius_m) << "a 3-D tube would hold it";
  const std::vector<std::uint32_t> tube = trav.corridor(chain, opt.guide_radius_m);
  EXPECT_FALSE(std::binary_search(tube.begin(), tube.end(), beside.surfel));
  for (std::uint32_t i : chain) EXPECT_TRUE(std::binary_search(tube.begin(), tube.end(), i));
  from->setXYZYaw(beside.position.x(), beside.position.y(), beside.position.z(), 2.44);
  to->setXYZYaw(kScan002Goal.x(), kScan002Goal.y(), kScan002Goal.z(), 2.44);
  EXPECT_FALSE(si->checkMotion(from.get(), to.get()));
}

/// RRT* on scan_002 (above), 1 s per seed: before the route guide went round the seam, 0 of 3 runs at 5 s.
TEST(Scans, RrtStarReachesTheGoalBesideTheNeighbouringStrip) {
  PlannerOptions opt;
  opt.planner = "RRTstar";
  opt.time_s = 1.0;
  int exact = 0;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    ompl::RNG::setSeed(seed);
    SurfelPlanner planner(lidarScanAsBenchmarked(), RobotModel{}, opt);
    const PlanResult r = planner.plan(kScan002Start, kScan002Goal);
    exact += r.exact;
    if (r.exact) {
      EXPECT_LT((r.states.back().head<3>() - kScan002Goal.head<3>()).norm(), 0.25);
    }
  }
  EXPECT_GE(exact, 2) << "RRT* within 1 s, 3 seeds";
}

/// RRT* (a single tree, the paper's planner) to the dead end of the pockets scene's corridor: round its open end
/// and 17 m back inside it, between walls whose far sides the tree reaches first. With the route guide most seeds
/// arrive within the budget; without it none does (measured 0/8 at 3 s): the tree's nearest states to samples in
/// the corridor are behind its walls.
TEST(Pockets, RrtStarReachesTheDeadEndOfACorridorWithTheRouteGuide) {
  const SceneQuery q = makeScene("pockets").queries.at(1);
  ASSERT_EQ(q.name, "hall_to_corridor_end");
  int guided = 0, unguided = 0;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    for (const bool guide : {true, false}) {
      ompl::RNG::setSeed(seed);
      PlannerOptions opt;
      opt.planner = "RRTstar";
      opt.time_s = 5.0;
      if (!guide) opt.guide_sampling_fraction = 0.0;
      SurfelPlanner planner(sceneMap("pockets"), RobotModel{}, opt);
      const PlanResult r = planner.plan(q.start, q.goal);
      (guide ? guided : unguided) += r.exact;
      if (r.exact) {
        EXPECT_LT(r.states.back().x(), -5.0);  // at the dead end, inside the corridor
        EXPECT_GT(r.length_m, 40.0) << "round the corridor's open end";
      }
    }
  }
  EXPECT_GE(guided, 2) << "RRT* with the route guide, 3 seeds";
  EXPECT_GT(guided, unguided);
}

class HeadingTolerance : public ::testing::TestWithParam<MotionModel> {};

TEST_P(HeadingTolerance, ExactMeansWithinTheGoalsHeadingTolerance) {
  const auto map = std::make_shared<const SurfelMap>(SurfelMap::build(test::flatPlane(12.0, 0.1)));
  RobotModel robot;
  robot.motion_model = GetParam();
  robot.turning_radius_m = 2.0;
  for (const double tol_deg : {10.0, 90.0}) {
    ompl::RNG::setSeed(3);
    PlannerOptions opt;
    opt.planner = "RRTConnect";
    opt.time_s = 10.0;
    opt.goal_heading_tolerance_deg = tol_deg;
    SurfelPlanner planner(map, robot, opt);
    // The goal faces back towards the start: a car must turn round to arrive within the tolerance.
    const PlanResult r = planner.plan({-6.0, 0.0, 0.2, 0.0}, {6.0, 0.0, 0.2, kPi});
    ASSERT_TRUE(r.exact) << toString(GetParam()) << " " << tol_deg << ": " << r.message;
    const double end_yaw = r.states.back()[3];
    EXPECT_LE(std::abs(std::remainder(end_yaw - kPi, 2.0 * kPi)), tol_deg * kPi / 180.0 + 1e-6)
        << toString(GetParam()) << " ends at heading " << end_yaw;
    // The goal region says the same.
    const auto* goal = dynamic_cast<const SurfelGoal*>(planner.simpleSetup()->getGoal().get());
    ASSERT_NE(goal, nullptr);
    ob::ScopedState<ElevationStateSpace> wrong(planner.space());
    wrong->setXYZYaw(6.0, 0.0, r.goal.pose[2], kPi + (tol_deg + 5.0) * kPi / 180.0);
    EXPECT_FALSE(goal->isSatisfied(wrong.get()));
    wrong->setXYZYaw(6.0, 0.0, r.goal.pose[2], kPi + (tol_deg - 5.0) * kPi / 180.0);
    EXPECT_TRUE(goal->isSatisfied(wrong.get()));
  }
}

INSTANTIATE_TEST_SUITE_P(CarLike, HeadingTolerance, ::testing::Values(MotionModel::Dubins, MotionModel::ReedsShepp),
                         [](const auto& info) { return toString(info.param); });

}  // namespace
}  // namespace surfel_nav
