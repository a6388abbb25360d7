// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Numerical robustness: a map in UTM coordinates judges, costs and answers queries as the same map
// at the origin; degenerate neighbourhoods (lines, stacks of duplicates, walls, needles, micro-scale clusters,
// exactly min_neighbors points) never give NaN; every planner returns states inside the space bounds and on
// traversable surface only, on several scenes; and huge or far-off coordinates are an error or a map, never
// undefined behaviour (checked under UBSan by the sanitizer stage of scripts/test).
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "surfel_nav/surfel_nav.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

std::vector<Eigen::Vector3d> hills(double half) {
  return test::heightField(
      -half, half, -half, half, 0.1, [](double x, double y) { return 0.8 * std::sin(x / 3.0) * std::cos(y / 4.0); },
      0.01, 5);
}

std::vector<Eigen::Vector3d> shifted(std::vector<Eigen::Vector3d> pts, const Eigen::Vector3d& d) {
  for (auto& p : pts) p += d;
  return pts;
}

/// Every surfel of `map`: finite critics, cost in [0, M], finite unit upward normal when it has a plane.
void expectFiniteMap(const SurfelMap& map, const std::string& what) {
  SCOPED_TRACE(what);
  const double M = map.params().critics.max_cost;
  const Traversability view = test::buildTimeView(map);
  ASSERT_EQ(view.traversableIndices().size(), map.stats().traversable);
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Surfel& s = map.surfel(i);
    ASSERT_TRUE(s.center.allFinite()) << i;
    ASSERT_TRUE(std::isfinite(s.cost) && s.cost >= 0.f && s.cost <= M) << i << ": cost " << s.cost;
    ASSERT_TRUE(std::isfinite(s.tilt_deg) && std::isfinite(s.roughness_m) && std::isfinite(s.height_diff_m) &&
                std::isfinite(s.clearance_m))
        << i;
    if (s.failed & kTooFewPoints) {
      ASSERT_FALSE(s.traversable());
      ASSERT_EQ(s.cost, static_cast<float>(M)) << i;
    } else {
      ASSERT_TRUE(s.normal.allFinite()) << i;
      ASSERT_NEAR(s.normal.norm(), 1.0, 1e-4) << i;
      ASSERT_GE(s.normal.z(), 0.f) << i;
    }
    const Eigen::Vector3d e = map.elevatedPosition(i);
    ASSERT_TRUE(e.allFinite()) << i;
    ASSERT_FALSE(std::isnan(view.costAt(e))) << i;
    ASSERT_EQ(view.cost(static_cast<std::uint32_t>(i)), s.cost) << i;  // the build judged as the robot view does
    ASSERT_EQ(view.failed(static_cast<std::uint32_t>(i)), s.failed) << i;
  }
  // The robot's view of the map is as finite.
  const Traversability trav(std::make_shared<const SurfelMap>(map), RobotModel{});
  for (std::size_t i = 0; i < map.size(); ++i) {
    ASSERT_TRUE(std::isfinite(trav.cost(static_cast<std::uint32_t>(i)))) << i;
    ASSERT_FALSE(std::isnan(trav.costAt(map.elevatedPosition(i)))) << i;
  }
}

// ---- UTM coordinates ----------------------------------------------------------------------------------------

TEST(Robustness, UtmMapJudgesCostsAndAnswersQueriesAsAtTheOrigin) {
  const Eigen::Vector3d utm(600000.0, 6600000.0, 120.0);
  const auto pts = hills(8.0);
  const auto a = std::make_shared<const SurfelMap>(SurfelMap::build(pts));
  const auto b = std::make_shared<const SurfelMap>(SurfelMap::build(shifted(pts, utm)));
  ASSERT_EQ(a->size(), b->size());
  EXPECT_EQ(b->origin(), (a->origin() + utm));  // a whole-metre local origin: same local coordinates
  RobotModel robot;
  robot.critics.tilt_deg.max = 12.0;  // some surfels are refused, by the same critic in both maps
  const Traversability ta(a, robot), tb(b, robot);
  ASSERT_GT(ta.traversableIndices().size(), 0u);
  ASSERT_LT(ta.traversableIndices().size(), a->size());
  EXPECT_EQ(ta.traversableIndices(), tb.traversableIndices());
  for (std::uint32_t i = 0; i < a->size(); ++i) {
    ASSERT_EQ(ta.failed(i), tb.failed(i)) << i;
    ASSERT_NEAR(ta.cost(i), tb.cost(i), 1e-2) << i;
    ASSERT_NEAR((b->elevatedPosition(i) - utm - a->elevatedPosition(i)).norm(), 0.0, 1e-5) << i;
  }
  EXPECT_EQ(ta.regions(), tb.regions());
  // Queries at the same places give the same surfels, positions and costs.
  for (double x = -7.5; x <= 7.5; x += 1.7)
    for (double y = -7.5; y <= 7.5; y += 2.3) {
      const Eigen::Vector3d q(x, y, 0.25);
      const SurfacePoint sa = ta.snap(q, 1.0), sb = tb.snap(q + utm, 1.0);
      ASSERT_EQ(sa.surfel, sb.surfel) << x << " " << y;
      if (sa) {
        EXPECT_NEAR((sb.position - utm - sa.position).norm(), 0.0, 1e-5);
        EXPECT_EQ(a->occupant(sa.position).surfel, b->occupant(sb.position).surfel);
        EXPECT_NEAR(ta.costAt(sa.position), tb.costAt(sb.position), 1e-2);
      }
      const auto la = a->layersAt(x, y), lb = b->layersAt(x + utm.x(), y + utm.y());
      ASSERT_EQ(la.size(), lb.size());
      for (std::size_t k = 0; k < la.size(); ++k) EXPECT_NEAR(lb[k].position.z() - utm.z(), la[k].position.z(), 1e-5);
    }
  // The planner's view: the same state space bounds (shifted), snapping and path cost.
  SurfelPlanner pa(a, robot), pb(b, robot);
  const auto* sa = pa.space()->getSubspace(0)->as<ompl::base::SE2StateSpace>();
  const auto* sb = pb.space()->getSubspace(0)->as<ompl::base::SE2StateSpace>();
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(sb->getBounds().low[k] - utm[k], sa->getBounds().low[k], 1e-6);
    EXPECT_NEAR(sb->getBounds().high[k] - utm[k], sa->getBounds().high[k], 1e-6);
  }
  const Eigen::Vector4d start(-6, -6, 0.2, 0), offset(utm.x(), utm.y(), utm.z(), 0);
  const SnappedPose na = pa.snap(start), nb = pb.snap(start + offset);
  EXPECT_EQ(na.surfel, nb.surfel);
  EXPECT_NEAR((nb.pose - offset - na.pose).norm(), 0.0, 1e-5);
  std::vector<Eigen::Vector4d> line_a, line_b;
  for (int k = 0; k <= 100; ++k) {
    const Eigen::Vector3d p = a->snap(Eigen::Vector3d(-6 + 0.1 * k, -6 + 0.08 * k, 0.3), 1.0).position;
    line_a.emplace_back(p.x(), p.y(), p.z(), 0.0);
    line_b.push_back(line_a.back() + offset);
  }
  EXPECT_NEAR(pa.pathCost(line_a), pb.pathCost(line_b), 1e-3 * std::max(1.0, pa.pathCost(line_a)));
}

// ---- degenerate neighbourhoods ------------------------------------------------------------------------------

TEST(Robustness, DegenerateNeighbourhoodsNeverGiveNaN) {
  const auto ground = test::flatPlane(2.0, 0.05, 0.002);
  std::vector<std::pair<std::string, std::vector<Eigen::Vector3d>>> clouds;
  {  // a line of points well away from the ground: every neighbourhood on it is collinear
    auto c = ground;
    for (int i = 0; i < 200; ++i) c.emplace_back(5.0 + 0.01 * i, 5.0, 1.0);
    clouds.emplace_back("collinear line", c);
  }
  {  // stacks of exact duplicates, on and off the ground
    auto c = ground;
    for (int i = 0; i < 300; ++i) {
      c.emplace_back(0.5, 0.5, 0.0);
      c.emplace_back(6.0, -6.0, 2.0);
    }
    clouds.emplace_back("duplicate stacks", c);
  }
  {  // a vertical wall: normals horizontal, tilt 90 degrees
    auto c = ground;
    for (double z = 0.0; z <= 1.5; z += 0.05)
      for (double y = -2.0; y <= 2.0; y += 0.05) c.emplace_back(2.5, y, z);
    clouds.emplace_back("vertical wall", c);
  }
  {  // a vertical needle: collinear along z
    auto c = ground;
    for (int i = 0; i < 100; ++i) c.emplace_back(-3.0, -3.0, 0.02 * i);
    clouds.emplace_back("vertical needle", c);
  }
  {  // a micro-scale cluster: spreads of micrometres, far below float resolution of the neighbourhood
    auto c = ground;
    for (int i = 0; i < 50; ++i) c.emplace_back(4.0 + 1e-7 * (i % 7), 4.0 + 1e-7 * (i % 5), 1e-7 * (i % 3));
    clouds.emplace_back("micro cluster", c);
  }
  {  // exactly min_neighbors (8) points in a neighbourhood, and one fewer elsewhere
    auto c = ground;
    for (int i = 0; i < 8; ++i) c.emplace_back(-6.0 + 0.03 * (i % 3), 6.0 + 0.03 * (i / 3), 0.01 * (i % 2));
    for (int i = 0; i < 7; ++i) c.emplace_back(6.0 + 0.03 * (i % 3), 6.0 + 0.03 * (i / 3), 0.0);
    clouds.emplace_back("min_neighbors", c);
  }
  {  // two crossing planes (a sharp ridge) and a point cloud with one huge outlier below
    auto c = test::heightField(-2, 2, -2, 2, 0.05, [](double x, double) { return 2.0 * std::abs(x); });
    c.emplace_back(0.0, 0.0, -500.0);
    clouds.emplace_back("ridge and deep outlier", c);
  }
  for (const auto& [name, pts] : clouds)
    for (const PlaneFit fit : {PlaneFit::Ransac, PlaneFit::Pca}) {
      SurfelMapParams p;
      p.plane_fit = fit;
      const SurfelMap map = SurfelMap::build(pts, p);
      expectFiniteMap(map, name + (fit == PlaneFit::Pca ? " (PCA)" : " (RANSAC)"));
    }
}

TEST(Robustness, CriticsOfDegeneratePlanesAreFinite) {
  const float x[] = {0.f, 0.f, 0.f}, y[] = {0.f, 0.f, 0.f}, z[] = {0.f, 0.f, 0.f};
  for (const Eigen::Vector3f& n :
       {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(0.6f, 0.8f, 0)}) {
    const CriticValues c = CostCritics::measure(n, 0.f, x, y, z, 3);
    EXPECT_TRUE(std::isfinite(c.tilt_deg) && std::isfinite(c.roughness_m) && std::isfinite(c.height_diff_m) &&
                std::isfinite(c.clearance_m));
    const CriticValues none = CostCritics::measure(n, 0.f, x, y, z, 0);
    EXPECT_TRUE(std::isfinite(none.roughness_m));
    const CostCritics critics;
    EXPECT_TRUE(std::isfinite(critics.cost(c)));
  }
  // Zero-width ranges normalise to 0, not 0/0.
  CriticParams p;
  p.tilt_deg = {0.0, 0.0};
  p.roughness_m = {0.0, 0.0};
  const CostCritics narrow(p);
  EXPECT_TRUE(std::isfinite(narrow.cost({0.0, 0.0, 0.1, 0.1})));
}

// ---- planners stay inside the bounds and on the surface -----------------------------------------------------

struct PlannerScene {
  std::string name;
  std::shared_ptr<const SurfelMap> map;
  Eigen::Vector4d start, goal;
  RobotModel robot;
};

const std::vector<PlannerScene>& plannerScenes() {
  static const std::vector<PlannerScene> scenes = [] {
    std::vector<PlannerScene> s;
    // Rolling hills; the start and goal at opposite corners, near the bounds.
    s.push_back({"hills",
                 std::make_shared<const SurfelMap>(SurfelMap::build(hills(10.0))),
                 {-9.8, -9.8, 0.3, 0.0},
                 {9.8, 9.7, 0.3, 2.5},
                 RobotModel{}});
    // A deck 1.2 m above a road (two layers over the same x, y), planning on the road under the deck.
    auto road = test::heightField(
        -8, 8, -4, 4, 0.1, [](double, double) { return 0.0; }, 0.004, 9);
    const auto deck = test::heightField(
        -2, 2, -4, 4, 0.1, [](double, double) { return 1.2; }, 0.004, 10);
    road.insert(road.end(), deck.begin(), deck.end());
    RobotModel low;
    low.check_body = true;
    low.height_m = 0.8;
    s.push_back({"road_under_deck",
                 std::make_shared<const SurfelMap>(SurfelMap::build(road)),
                 {-7.5, -3.0, 0.2, 0.0},
                 {7.5, 3.0, 0.2, 0.0},
                 low});
    // A car-like robot (Dubins) on the hills.
    RobotModel car;
    car.motion_model = MotionModel::Dubins;
    car.turning_radius_m = 1.5;
    s.push_back({"hills_dubins", s.front().map, {-8.0, -8.0, 0.3, 0.0}, {8.0, 8.0, 0.3, 1.0}, car});
    return s;
  }();
  return scenes;
}

void expectInsideAndOnSurface(const SurfelPlanner& planner, const PlanResult& r, const std::string& what) {
  SCOPED_TRACE(what);
  const auto& space = planner.space();
  ompl::base::ScopedState<ElevationStateSpace> st(space);
  const Traversability& trav = planner.traversability();
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const Eigen::Vector4d& s = r.states[k];
    ASSERT_TRUE(s.allFinite()) << k;
    ASSERT_GE(s[3], -M_PI) << k;
    ASSERT_LT(s[3], M_PI + 1e-12) << k;
    st->setXYZYaw(s[0], s[1], s[2], s[3]);
    ASSERT_TRUE(space->satisfiesBounds(st.get())) << "state " << k << " outside the bounds: " << s.transpose();
    const SurfacePoint occ = trav.occupant(s.head<3>());
    ASSERT_TRUE(occ) << "state " << k << " off the surface: " << s.transpose();
    ASSERT_TRUE(trav.traversable(occ.surfel)) << "state " << k << " on non-traversable ground: " << s.transpose();
    ASSERT_LE(std::abs(occ.offset_m), 0.5 * planner.traversability().map().params().volume_thickness_m + 1e-6) << k;
  }
}

class EveryPlannerStays : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(EveryPlannerStays, InsideTheBoundsAndOnTheSurface) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const std::string planner_name = std::get<0>(GetParam());
  const PlannerScene& scene = plannerScenes()[std::get<1>(GetParam())];
  PlannerOptions opt;
  opt.planner = planner_name;
  opt.time_s = 1.0;  // exactness is not the point here: any returned path, exact or approximate, is checked
  SurfelPlanner planner(scene.map, scene.robot, opt);
  const PlanResult r = planner.plan(scene.start, scene.goal);
  if (!r.solved) {
    EXPECT_FALSE(r.message.empty());
    return;
  }
  ASSERT_GE(r.states.size(), 1u);
  expectInsideAndOnSurface(planner, r, planner_name + " on " + scene.name);
  EXPECT_TRUE(std::isfinite(r.length_m) && std::isfinite(r.cost) && std::isfinite(r.objective_cost));
}

INSTANTIATE_TEST_SUITE_P(Planners, EveryPlannerStays,
                         ::testing::Combine(::testing::ValuesIn(plannerNames()), ::testing::Values(0, 1, 2)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + plannerScenes()[std::get<1>(info.param)].name;
                         });

// ---- huge and far-off coordinates: an error or a map, never undefined behaviour -----------------------------

/// Builds, accepting a CloudError (with a message) or a finite map; anything else fails.
void expectErrorOrFiniteMap(const std::string& what, const std::vector<Eigen::Vector3d>& pts,
                            const SurfelMapParams& p = {}) {
  SCOPED_TRACE(what);
  try {
    const SurfelMap map = SurfelMap::build(pts, p);
    expectFiniteMap(map, what);
  } catch (const CloudError& e) {
    EXPECT_FALSE(std::string(e.what()).empty());
  }
}

TEST(Robustness, HugeVerticalExtentIsAnErrorOrAMap) {
  // A ground plane and one point a billion metres up (or at the float limit): the voxel index of that point
  // along z does not fit an int.
  for (const double z : {1e9, 1e12, 3e38, 1e300}) {
    auto pts = test::flatPlane(1.0, 0.05);
    pts.emplace_back(0.3, 0.3, z);
    expectErrorOrFiniteMap("z = " + std::to_string(z), pts);
  }
}

TEST(Robustness, VoxelFilterWithAFarOutlierIsAnErrorOrAMap) {
  SurfelMapParams p;
  p.preprocess.voxel_leaf_m = 0.1;
  for (const double x : {1e18, 1e30, -1e300}) {
    auto pts = test::flatPlane(1.0, 0.05);
    pts.emplace_back(x, 0.0, 0.0);
    expectErrorOrFiniteMap("outlier x = " + std::to_string(x), pts, p);
  }
}

TEST(Robustness, OutlierRemovalOnStacksOfDuplicatesIsNotQuadratic) {
  // A plane with 40 000 copies of one point on it (a sensor that stalled, merged scans): the statistical
  // outlier removal's k-d tree cannot split identical points, so every query scans the whole stack.
  const auto plane = test::flatPlane(2.0, 0.05);
  std::vector<Eigen::Vector3d> distinct = test::flatPlane(4.0, 0.04), stacked = plane;
  stacked.insert(stacked.end(), 40000, Eigen::Vector3d(0.5, 0.5, 0.0));
  SurfelMapParams p;
  p.preprocess.sor_k = 8;
  p.num_threads = 1;
  const auto seconds = [&](const std::vector<Eigen::Vector3d>& pts) {
    const auto t0 = std::chrono::steady_clock::now();
    SurfelMap::build(pts, p);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const double t_distinct = seconds(distinct), t_stacked = seconds(stacked);
  EXPECT_LT(t_stacked, 5.0 * t_distinct + 0.2) << distinct.size() << " distinct points: " << t_distinct << " s; "
                                               << stacked.size() << " with 40000 duplicates: " << t_stacked << " s";
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Robustness, QueriesAtNonFinitePositionsFindNothing) {
  // NaN or Inf in a query (a planner's uninitialised state, a user's bad input) answers "nothing here": no
  // surface, no surfel, cost M, never an out-of-range column index.
  const SurfelMap map = SurfelMap::build(test::flatPlane(2.0, 0.05));
  const Traversability view = test::buildTimeView(map);
  const double M = map.params().critics.max_cost;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(kNaN, 0, 0.2), Eigen::Vector3d(0, kNaN, 0.2), Eigen::Vector3d(0, 0, kNaN),
        Eigen::Vector3d(kInf, 0, 0.2), Eigen::Vector3d(0, -kInf, 0.2)}) {
    SCOPED_TRACE(testing::Message() << p.transpose());
    EXPECT_FALSE(map.surfaceNear(p, 1.0));
    EXPECT_FALSE(view.snap(p, 1.0));
    EXPECT_FALSE(map.occupant(p));
    EXPECT_TRUE(map.nearestSurfels(p, 4, 1.0).empty());
    EXPECT_EQ(view.costAt(p), M);
    EXPECT_FALSE(view.traversableAt(p));
    EXPECT_TRUE(map.layersAt(p.x(), p.y()).empty() || std::isfinite(p.x() + p.y()));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = p;
    EXPECT_FALSE(map.anyPointInBox(pose, {0.5, 0.5, 0.5}));
  }
  EXPECT_FALSE(map.surfaceNear({0, 0, 0.2}, kNaN));
  EXPECT_FALSE(view.snap({0, 0, 0.2}, kNaN));
}

TEST(Robustness, SubMillimetreVoxelIsAParameterError) {
  // Below 1 mm the float local frame cannot hold a voxel and the z voxel index can overflow an int.
  SurfelMapParams p;
  for (const double ds : {1e-300, 1e-9, 5e-5, 0.99e-3}) {
    p.sampling_voxel_m = ds;
    p.neighbor_radius_m = 3.0 * ds;
    test::expectThrowsWith<ParameterError>("d_s = " + std::to_string(ds) + " m",
                                           [&] { SurfelMap::build(test::flatPlane(1.0, 0.05), p); },
                                           {"sampling_voxel_m"});
  }
}

TEST(Robustness, TinyVoxelOverAWideCloudWithAMemoryLimitIsRefused) {
  // d_s = 1 mm is valid, but over a 200 m extent its dense grids would need hundreds of GB.
  SurfelMapParams p;
  p.sampling_voxel_m = 1e-3;
  p.neighbor_radius_m = 3e-3;
  p.memory_limit_bytes = std::size_t{1} << 30;
  auto pts = test::flatPlane(1.0, 0.05);
  pts.emplace_back(200.0, 200.0, 0.0);
  test::expectThrowsWith<CloudError>("a 1 mm voxel over 200 m under a 1 GiB limit", [&] { SurfelMap::build(pts, p); },
                                     {"memory"});
}

TEST(Robustness, OutlierRemovalDropsAPointWhoseDistancesOverflow) {
  // A point at 1e300 m: its squared distances are Inf. It must go, and only it: the statistics of the others
  // stay finite (they used to become NaN and remove every point).
  SurfelMapParams p;
  p.preprocess.sor_k = 8;
  for (const double x : {1e300, -1e300, 1e200}) {
    SCOPED_TRACE(x);
    auto pts = test::flatPlane(2.0, 0.05);
    const std::size_t plane = pts.size();
    pts.emplace_back(x, 0.0, 0.0);
    const SurfelMap map = SurfelMap::build(pts, p);
    EXPECT_GE(map.stats().points_used, plane * 9 / 10);
    EXPECT_LE(map.stats().points_used, plane);
    expectFiniteMap(map, "outlier x = " + std::to_string(x));
  }
}

TEST(Robustness, OutlierRemovalKeepsAPointFarBeyondAnyMapOutOfItsStatistics) {
  // A point 1e151 m out has finite squared distances (~1e302) and so a finite mean distance ~1e151: in the
  // statistics it made the limit ~1e149 m, and the filter kept a real outlier 20 m above the plane. Beyond
  // 1e150 m a point is an outlier without entering them.
  SurfelMapParams p;
  p.preprocess.sor_k = 8;
  p.preprocess.sor_stddev = 1.0;
  for (const double x : {1e151, -1e153}) {
    SCOPED_TRACE(x);
    auto pts = test::flatPlane(2.0, 0.05);
    const std::size_t plane = pts.size();
    pts.emplace_back(0.0, 0.0, 20.0);
    pts.emplace_back(x, 0.0, 0.0);
    const SurfelMap map = SurfelMap::build(pts, p);
    EXPECT_LE(map.stats().points_used, plane);
    EXPECT_GE(map.stats().points_used, plane * 9 / 10);
    for (const Surfel& s : map.surfels()) EXPECT_LT(s.center.z(), 1.0) << "the point 20 m up made a surfel";
  }
}

TEST(Robustness, OutlierRemovalOnACloudOfRandomDoublesIsNotQuadratic) {
  // Random bit patterns as coordinates (a binary file read with the wrong field types). Queries from points
  // whose squared distances to the rest overflow (a coordinate beyond ~1e154) visited most of the k-d tree:
  // 160 000 such doubles took 43 s in a release build before the cloud was refused for its extent. Those
  // points are outliers without a search now, so the whole cloud costs about what its points within 1e150 m
  // cost alone (both refused for their extent).
  std::mt19937_64 rng(7);
  std::vector<Eigen::Vector3d> wild, near;
  while (wild.size() < 30000) {
    Eigen::Vector3d q;
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t bits = rng();
      std::memcpy(&q[k], &bits, sizeof(double));
    }
    if (!q.allFinite()) continue;
    wild.push_back(q);
    if (q.cwiseAbs().maxCoeff() <= 1e150) near.push_back(q);
  }
  SurfelMapParams p;
  p.preprocess.sor_k = 8;
  p.num_threads = 1;
  const auto seconds = [&](const std::vector<Eigen::Vector3d>& pts) {
    const auto t0 = std::chrono::steady_clock::now();
    test::expectThrowsWith<CloudError>("random doubles", [&] { SurfelMap::build(pts, p); }, {"spans"});
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const double t_near = seconds(near), t_wild = seconds(wild);
  EXPECT_LT(t_wild, 2.0 * t_near + 0.05) << near.size() << " points within 1e150 m: " << t_near << " s; all "
                                         << wild.size() << ": " << t_wild << " s";
}

}  // namespace
}  // namespace surfel_nav
