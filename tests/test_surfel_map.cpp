// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// SurfelMap: layers, queries, occupancy volume, determinism, large coordinates, save/load and export.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <unistd.h>

#include "io/checksum.hpp"
#include "map/occupant_lanes.hpp"
#include "surfel_nav/io/map_io.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/map/preprocess.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

namespace fs = std::filesystem;

/// A road (z = 0, 30 m x 30 m) with a flat deck 5 m above it over x in [-6, 6], y in [-2, 2].
std::vector<Eigen::Vector3d> roadUnderDeck() {
  auto pts = test::heightField(
      -15, 15, -15, 15, 0.1, [](double, double) { return 0.0; }, 0.005, 3);
  const auto deck = test::heightField(
      -6, 6, -2, 2, 0.1, [](double, double) { return 5.0; }, 0.005, 4);
  pts.insert(pts.end(), deck.begin(), deck.end());
  return pts;
}

/// 80 storeys 3 m apart over 2 m x 2 m (scanned: 5 mm noise): far more surfels over one x, y than a query keeps
/// on its stack (64).
std::vector<Eigen::Vector3d> eightyStoreys() {
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 80; ++k) {
    const auto floor = test::heightField(
        -1, 1, -1, 1, 0.1, [k](double, double) { return 3.0 * k; }, 0.005, 10 + k);
    pts.insert(pts.end(), floor.begin(), floor.end());
  }
  return pts;
}

std::vector<Eigen::Vector3d> hills(double half = 12.0) {
  return test::heightField(
      -half, half, -half, half, 0.1, [](double x, double y) { return 1.5 * std::sin(x / 4.0) * std::cos(y / 5.0); },
      0.02);
}

std::string tmpPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("surfel_nav_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(SurfelMap, BridgeKeepsTwoLayers) {
  const SurfelMap map = SurfelMap::build(roadUnderDeck());
  EXPECT_EQ(map.stats().max_layers, 2u);
  const double de = map.params().elevation_m;
  const auto layers = map.layersAt(0.3, 0.4);
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_NEAR(layers[0].position.z(), 0.0 + de, 0.02);
  EXPECT_NEAR(layers[1].position.z(), 5.0 + de, 0.02);
  for (const auto& l : layers) {
    EXPECT_TRUE(map.surfel(l.surfel).traversable());
    EXPECT_LT(map.surfel(l.surfel).cost, 20.0);
  }
  // Queries near each height find that layer and never the other one.
  EXPECT_NEAR(map.surfaceNear({0.3, 0.4, 4.9}, 1.0).position.z(), 5.0 + de, 0.02);
  EXPECT_NEAR(map.surfaceNear({0.3, 0.4, 0.5}, 1.0).position.z(), de, 0.02);
  EXPECT_FALSE(map.surfaceNear({0.3, 0.4, 2.6}, 1.0));
  EXPECT_NEAR(map.occupant({0.3, 0.4, 5.25}).position.z(), 5.0 + de, 0.02);
  EXPECT_NEAR(map.occupant({0.3, 0.4, 0.15}).position.z(), de, 0.02);
  EXPECT_FALSE(map.occupant({0.3, 0.4, 1.5}));
  // Outside the deck there is one layer.
  EXPECT_EQ(map.layersAt(10.0, 10.0).size(), 1u);
}

TEST(SurfelMap, LayersAtFindsEveryFloorOfATallStackIntoAReusedBuffer) {
  const SurfelMap stack = SurfelMap::build(eightyStoreys());
  const double de = stack.params().elevation_m;
  std::vector<SurfacePoint> buffer(3);  // stale contents: the call clears them
  stack.layersAt(0.05, 0.05, buffer);
  ASSERT_EQ(buffer.size(), 80u);
  for (std::size_t k = 0; k < buffer.size(); ++k) EXPECT_NEAR(buffer[k].position.z(), 3.0 * k + de, 0.02) << k;
  const auto same = [](const std::vector<SurfacePoint>& a, const std::vector<SurfacePoint>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k].surfel != b[k].surfel || a[k].position != b[k].position || a[k].lateral_m != b[k].lateral_m)
        return false;
    return true;
  };
  EXPECT_TRUE(same(buffer, stack.layersAt(0.05, 0.05)));
  // The buffer form and the returning form agree over a bridge, on and off the deck, and off the map.
  const SurfelMap bridge = SurfelMap::build(roadUnderDeck());
  for (double x = -16.0; x <= 16.0; x += 0.7)
    for (double y = -3.0; y <= 3.0; y += 0.45) {
      bridge.layersAt(x, y, buffer);
      EXPECT_TRUE(same(buffer, bridge.layersAt(x, y))) << x << ", " << y;
    }
  bridge.layersAt(100.0, 100.0, buffer);
  EXPECT_TRUE(buffer.empty());
}

/// The maps both lane tests use: a bridge, a voxelised and a z-quantised car park (ramps, slabs scanned on both
/// faces) and 80 storeys over one spot (more records than the lanes hold: the portable fallback).
std::vector<SurfelMap> laneTestMaps() {
  const std::vector<Eigen::Vector3d> car_park = makeScene("car_park").points;
  return {SurfelMap::build(roadUnderDeck()), SurfelMap::build(voxelDownsample(car_park, 0.2)),
          SurfelMap::build(quantizeZ(voxelDownsample(car_park, 0.2), 0.2)), SurfelMap::build(eightyStoreys())};
}

/// Query k of a lane test: odd k anywhere in the map's box (`bounds`, computed once: a walk over every surfel)
/// grown by 1 m, even k within 0.1 m horizontally and 0.3 m vertically of a random surfel's elevated centre (as a
/// motion's line or a sampled state is).
Eigen::Vector3d laneTestPoint(const SurfelMap& map, const Eigen::AlignedBox3d& bounds, std::mt19937_64& rng, int k) {
  const Eigen::Vector3d lo = bounds.min() - Eigen::Vector3d::Constant(1.0);
  const Eigen::Vector3d hi = bounds.max() + Eigen::Vector3d::Constant(1.0);
  Eigen::Vector3d p;
  for (int d = 0; d < 3; ++d) p[d] = std::uniform_real_distribution<double>(lo[d], hi[d])(rng);
  if (k % 2 == 0) {
    const Eigen::Vector3d& e = map.elevatedPosition(static_cast<std::size_t>(rng() % map.size()));
    p = e + Eigen::Vector3d(0.1 * ((rng() % 21) - 10.0) / 10.0, 0.1 * ((rng() % 21) - 10.0) / 10.0,
                            0.3 * ((rng() % 21) - 10.0) / 10.0);
  }
  return p;
}

/// Whether two answers are the same bit for bit: surfel, position, lateral and axial distances.
::testing::AssertionResult samePoint(const SurfacePoint& got, const SurfacePoint& expected) {
  if (got.surfel == expected.surfel && got.position == expected.position && got.lateral_m == expected.lateral_m &&
      got.offset_m == expected.offset_m)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "surfel " << got.surfel << " vs " << expected.surfel << ", position "
                                       << got.position.transpose() << " vs " << expected.position.transpose()
                                       << ", lateral " << got.lateral_m << " vs " << expected.lateral_m
                                       << ", offset " << got.offset_m << " vs " << expected.offset_m;
}

TEST(SurfelMap, OccupantOnSurfaceIsSurfaceNearThenOccupantBitForBit) {
  // The one-walk query against its two-query definition: over a bridge, a voxelised and a z-quantised car park
  // (ramps, slabs scanned on both faces), and 80 storeys over one spot (more candidates than one walk keeps:
  // its fallback), at random points in, over, under and beside each map. Where the CPU has AVX2,
  // occupantOnSurface takes eight records at a time (occupant_lanes.cpp): the portable code must give the same.
  std::cout << "occupantOnSurface by " << (detail::haveOccupantLanes() ? "AVX2 lanes" : "the portable code")
            << " on this CPU\n";
  const std::vector<SurfelMap> maps = laneTestMaps();
  std::mt19937_64 rng(3);
  int on_surface = 0, occupied = 0;
  for (const SurfelMap& map : maps) {
    const Eigen::AlignedBox3d bounds = map.bounds();
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d line = laneTestPoint(map, bounds, rng, k);
      const SurfacePoint s = map.surfaceNear(line, std::numeric_limits<double>::infinity());
      const Eigen::Vector3d expected_on(line.x(), line.y(), s ? s.position.z() : line.z());
      const SurfacePoint expected = map.occupant(expected_on);
      Eigen::Vector3d on;
      const SurfacePoint got = map.occupantOnSurface(line, on);
      ASSERT_EQ(on, expected_on) << line.transpose();
      ASSERT_TRUE(samePoint(got, expected)) << line.transpose();
      Eigen::Vector3d portable_on;
      const SurfacePoint portable = detail::occupantOnSurfacePortable(map, line, portable_on);
      ASSERT_EQ(portable_on, expected_on) << line.transpose();
      ASSERT_TRUE(samePoint(portable, expected)) << line.transpose();
      on_surface += s ? 1 : 0;
      occupied += got ? 1 : 0;
    }
  }
  EXPECT_GT(occupied, 20000);  // most of the near-surface half
  EXPECT_GT(on_surface, occupied);
  Eigen::Vector3d on;
  EXPECT_FALSE(maps[0].occupantOnSurface({std::nan(""), 0.0, 0.0}, on));
  EXPECT_TRUE(std::isnan(on.x()));
}

TEST(SurfelMap, OccupantByLanesIsThePortableCodeBitForBit) {
  // Where the CPU has AVX2, occupant() (every state a validity check tests) takes eight records at a time
  // (occupant_lanes.cpp): over a bridge, a voxelised and a z-quantised car park and 80 storeys over one spot (more
  // records than the lanes hold: the portable fallback), at random points in, over, under and beside each map,
  // with both volume models, it must give the portable answer bit for bit.
  std::cout << "occupant by " << (detail::haveOccupantLanes() ? "AVX2 lanes" : "the portable code")
            << " on this CPU\n";
  const std::vector<SurfelMap> maps = laneTestMaps();
  std::mt19937_64 rng(5);
  int occupied = 0, empty = 0;
  for (const SurfelMap& map : maps) {
    const Eigen::AlignedBox3d bounds = map.bounds();
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d p = laneTestPoint(map, bounds, rng, k);
      for (const VolumeModel model : {VolumeModel::Waffle, VolumeModel::Cylinder}) {
        const SurfacePoint got = map.occupant(p, model), portable = detail::occupantPortable(map, p, model);
        ASSERT_TRUE(samePoint(got, portable)) << p.transpose();
        (got ? occupied : empty) += 1;
      }
    }
  }
  EXPECT_GT(occupied, 30000);  // most of the near-volume half, twice
  EXPECT_GT(empty, 60000);     // most of the random half, twice
  EXPECT_FALSE(maps[0].occupant({std::nan(""), 0.0, 0.0}));
}

TEST(SurfelMap, OccupantIsTheNearestAxisAmongEveryVolumeThatHoldsThePoint) {
  // occupant() against its definition over every surfel (inCylinder), on a bridge and a voxelised car park
  // (ramps, slabs scanned on both faces): the result holds p, and no other volume that holds p has its axis
  // nearer. The grid reads the columns the r_s disc touches, so a volume whose centre lies farther than r_s
  // horizontally (a tilted surfel's axis) may be missed: points with such a volume are not compared.
  const std::vector<SurfelMap> maps = {SurfelMap::build(roadUnderDeck()),
                                       SurfelMap::build(voxelDownsample(makeScene("car_park").points, 0.2))};
  std::mt19937_64 rng(11);
  int compared = 0, held = 0;
  for (const SurfelMap& map : maps) {
    const double r = map.params().surfaceReach();
    for (int k = 0; k < 1500; ++k) {
      const Eigen::Vector3d& e = map.elevatedPosition(static_cast<std::size_t>(rng() % map.size()));
      const Eigen::Vector3d p =
          e + Eigen::Vector3d(0.3 * ((rng() % 21) - 10.0) / 10.0, 0.3 * ((rng() % 21) - 10.0) / 10.0,
                              0.2 * ((rng() % 21) - 10.0) / 10.0);
      // The axis distance of p from surfel i's volume, for every volume that holds it.
      std::vector<std::pair<double, std::uint32_t>> holders;
      bool beyond_reach = false;
      for (std::uint32_t i = 0; i < map.size(); ++i) {
        if (!map.inCylinder(i, p)) continue;
        const Eigen::Vector3d q = p - map.elevatedPosition(i);
        const Eigen::Vector3d n = map.surfel(i).normal.cast<double>();
        holders.emplace_back((q - q.dot(n) * n).norm(), i);
        beyond_reach = beyond_reach || q.head<2>().norm() > 0.95 * r;
      }
      if (beyond_reach) continue;
      ++compared;
      const SurfacePoint got = map.occupant(p);
      ASSERT_EQ(static_cast<bool>(got), !holders.empty()) << p.transpose();
      if (holders.empty()) continue;
      ++held;
      ASSERT_TRUE(map.inCylinder(got.surfel, p)) << p.transpose();
      const double best = std::min_element(holders.begin(), holders.end())->first;
      const auto mine =
          std::find_if(holders.begin(), holders.end(), [&](const auto& h) { return h.second == got.surfel; });
      ASSERT_NE(mine, holders.end());
      EXPECT_LE(mine->first, best + 1e-5) << p.transpose();
      EXPECT_NEAR(got.lateral_m, mine->first, 1e-5);
    }
  }
  EXPECT_GT(compared, 2000);
  EXPECT_GT(held, 1000);
}

TEST(SurfelMap, SmallLedgesHighAboveTheGroundAreFoundWhereverTheyStand) {
  // A long strip of ground (24 m x 6 m: more columns along x than y) with 0.6 m ledges 2.5 m up, at the grid's
  // corners, across its tile borders (8 columns) and in between. Queries skip the parts of the grid whose
  // surfaces lie all far above or below them: each ledge is still found from its own height, and nothing is
  // found at that height beside a ledge, nor below the ground.
  std::vector<Eigen::Vector3d> pts = test::heightField(
      -12, 12, -3, 3, 0.1, [](double, double) { return 0.0; }, 0.005, 5);
  const std::vector<Eigen::Vector2d> ledges = {{-11.6, -2.6}, {11.6, 2.6}, {-11.6, 2.6}, {11.6, -2.6}, {-10.4, -1.4},
                                               {-8.8, 0.2},   {0.0, 0.0},  {3.2, -1.6},  {6.4, 1.6},   {9.6, 0.3}};
  for (const Eigen::Vector2d& c : ledges) {
    const auto top = test::heightField(
        c.x() - 0.3, c.x() + 0.3, c.y() - 0.3, c.y() + 0.3, 0.1, [](double, double) { return 2.5; }, 0.005, 6);
    pts.insert(pts.end(), top.begin(), top.end());
  }
  const SurfelMap map = SurfelMap::build(pts);
  const double de = map.params().elevation_m;
  for (const Eigen::Vector2d& c : ledges) {
    const Eigen::Vector3d on(c.x(), c.y(), 2.5 + de);
    const SurfacePoint occ = map.occupant(on);
    ASSERT_TRUE(occ) << c.transpose();
    EXPECT_NEAR(map.elevatedPosition(occ.surfel).z(), 2.5 + de, 0.05) << c.transpose();
    const SurfacePoint s = map.surfaceNear(on + Eigen::Vector3d(0, 0, 0.2), 0.3);
    ASSERT_TRUE(s) << c.transpose();
    EXPECT_NEAR(s.position.z(), 2.5 + de, 0.05);
    Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
    box.translation() = Eigen::Vector3d(c.x(), c.y(), 2.5);
    EXPECT_TRUE(map.anyPointInBox(box, {0.1, 0.1, 0.05})) << c.transpose();
    // 1.5 m beside it, at its height: nothing; the ground below it is still there.
    const Eigen::Vector3d beside(c.x() + (c.x() < 0 ? 1.5 : -1.5), c.y(), 2.5 + de);
    EXPECT_FALSE(map.occupant(beside)) << c.transpose();
    EXPECT_FALSE(map.surfaceNear(beside, 0.5)) << c.transpose();
    EXPECT_NEAR(map.surfaceNear(Eigen::Vector3d(beside.x(), beside.y(), de), 0.5).position.z(), de, 0.05);
    EXPECT_FALSE(map.occupant(Eigen::Vector3d(c.x(), c.y(), -1.0))) << c.transpose();
  }
}

TEST(SurfelMap, TheExactFloorsOfASimulatedBuildingAreSeparateSurfacesNotALattice) {
  // Five flat floors 3 m apart with exact heights (a simulator's scan without noise): every height a multiple of
  // 3 m, as on a voxel lattice, but far coarser than a neighbourhood. Each floor is its own level surface.
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 5; ++k) {
    const auto floor = test::heightField(-4, 4, -4, 4, 0.1, [k](double, double) { return 3.0 * k; });
    pts.insert(pts.end(), floor.begin(), floor.end());
  }
  const SurfelMap map = SurfelMap::build(pts);
  EXPECT_EQ(map.stats().z_quantum_m, 0.0);
  EXPECT_EQ(map.stats().max_layers, 5u);
  const auto layers = map.layersAt(0.05, 0.05);
  ASSERT_EQ(layers.size(), 5u);
  for (std::size_t k = 0; k < layers.size(); ++k) {
    EXPECT_NEAR(layers[k].position.z(), 3.0 * k + map.params().elevation_m, 0.01) << k;
    EXPECT_GT(map.surfel(layers[k].surfel).normal.z(), 0.999) << k;  // level, not fitted across the floors
  }
}

TEST(SurfelMap, SnapPrefersTheNearestLayer) {
  const SurfelMap map = SurfelMap::build(roadUnderDeck());
  const Traversability view = test::buildTimeView(map);
  const double de = map.params().elevation_m;
  // (0, 0, 3.0): the deck's elevated layer is 2.2 m above, the road's 2.8 m below.
  EXPECT_NEAR(view.snap({0.0, 0.0, 3.0}, 3.0).position.z(), 5.0 + de, 0.02);
  EXPECT_NEAR(view.snap({0.0, 0.0, 2.0}, 3.0).position.z(), de, 0.02);
  EXPECT_FALSE(view.snap({0.0, 0.0, 2.0}, 1.0));
  // Beside the map the nearest surfel's elevated centre is returned.
  const auto edge = view.snap({15.4, 0.0, 0.2}, 1.0);
  ASSERT_TRUE(edge);
  EXPECT_LE(edge.position.x(), 15.05);
}

TEST(SurfelMap, OccupancyVolumeWaffleConvergesToCylinder) {
  const auto pts = test::flatPlane(3.0, 0.05);
  for (const double step : {0.05, 0.03, 0.001}) {
    SurfelMapParams params;
    params.waffle_step_m = step;
    params.volume_thickness_m = 0.4;
    const SurfelMap map = SurfelMap::build(pts, params);
    const auto sp = map.surfaceNear({0.0, 0.0, 0.2}, 0.5);
    ASSERT_TRUE(sp);
    const std::size_t i = sp.surfel;
    const Eigen::Vector3d e = map.elevatedPosition(i);
    // Half height of the waffle: (floor(t / 2s) + 1/2) s, within s/2 of the cylinder's t/2.
    const double waffle_half = (std::floor(0.2 / step + 1e-9) + 0.5) * step;
    EXPECT_LE(std::abs(waffle_half - 0.2), step / 2 + 1e-9);
    EXPECT_TRUE(map.inCylinder(i, e + Eigen::Vector3d(0, 0, 0.199)));
    EXPECT_FALSE(map.inCylinder(i, e + Eigen::Vector3d(0, 0, 0.201)));
    EXPECT_TRUE(map.inWaffle(i, e + Eigen::Vector3d(0, 0, waffle_half - 1e-4)));
    EXPECT_FALSE(map.inWaffle(i, e + Eigen::Vector3d(0, 0, waffle_half + 1e-4)));
    EXPECT_FALSE(map.inCylinder(i, e + Eigen::Vector3d(1.0, 0, 0)));  // beyond the lateral reach
    EXPECT_EQ(map.occupant(e + Eigen::Vector3d(0, 0, 0.15), VolumeModel::Waffle).surfel, i);
  }
}

TEST(SurfelMap, ElevatedSurfelsFollowTheNormal) {
  const double a = test::rad(15.0);
  const auto f = [&](double x, double) { return std::tan(a) * x; };
  const SurfelMap map = SurfelMap::build(test::heightField(-4, 4, -4, 4, 0.05, f, 0.0));
  for (std::size_t i = 0; i < map.size(); i += 97) {
    const Surfel& s = map.surfel(i);
    if (!s.traversable()) continue;
    const Eigen::Vector3d d = map.elevatedPosition(i) - s.center;  // eq. 7: v_s + d_e n_s
    EXPECT_NEAR(d.norm(), map.params().elevation_m, 1e-6);
    EXPECT_NEAR(d.normalized().dot(Eigen::Vector3d(-std::sin(a), 0, std::cos(a))), 1.0, 1e-4);
  }
}

TEST(SurfelMap, CostsAndQueriesAtPoints) {
  auto pts = test::flatPlane(4.0, 0.05);
  for (auto& p : pts)
    if (p.x() > 1.0) p.z() = std::tan(test::rad(30.0)) * (p.x() - 1.0);  // too steep beyond x = 1
  const SurfelMap map = SurfelMap::build(pts);
  const Traversability view = test::buildTimeView(map);
  const double de = map.params().elevation_m;
  EXPECT_TRUE(view.traversableAt({-2.0, 0.0, de}));
  EXPECT_LT(view.costAt({-2.0, 0.0, de}), 5.0);
  EXPECT_FALSE(view.traversableAt({3.0, 0.0, std::tan(test::rad(30.0)) * 2.0 + de / std::cos(test::rad(30.0))}));
  EXPECT_DOUBLE_EQ(view.costAt({-2.0, 0.0, 3.0}), map.params().critics.max_cost);  // off the volume
  const auto near = map.nearestSurfels({-2.0, 0.0, de}, 5, 1.0);
  ASSERT_EQ(near.size(), 5u);
  double last = 0.0;
  for (auto i : near) {
    const double d = (map.elevatedPosition(i) - Eigen::Vector3d(-2.0, 0.0, de)).norm();
    EXPECT_GE(d, last);
    last = d;
  }
  std::size_t trav = 0;
  for (auto i : view.traversableIndices()) trav += map.surfel(i).traversable();
  EXPECT_EQ(trav, map.stats().traversable);
  EXPECT_GT(map.stats().traversable, 0u);
  EXPECT_LT(map.stats().traversable, map.size());
}

TEST(SurfelMap, BoxQueryFindsCloudPoints) {
  const SurfelMap map = SurfelMap::build(roadUnderDeck());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0, 0, 2.5);
  EXPECT_FALSE(map.anyPointInBox(pose, {1.0, 0.5, 2.0}));  // between road and deck
  EXPECT_TRUE(map.anyPointInBox(pose, {1.0, 0.5, 2.6}));   // reaches the deck (and road)
  pose.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(map.anyPointInBox(pose, {6.0, 0.3, 0.3}));  // tilted 0.5 rad: its ends reach the deck/road
}

TEST(SurfelMap, BoxQueryAgreesWithEveryPointOfTheCloudForAnyPoseAndShape) {
  // Rough ground on a 10 % slope and a 0.3 m deck scanned on both faces over part of it; bodies just above the
  // ground (the robot's box starts a clearance over it), grazing it at a tilt, under and through the deck, and
  // arbitrary turns: whatever the query's candidate window, its answer is that of testing every point.
  std::vector<Eigen::Vector3d> cloud = test::heightField(
      -6, 6, -6, 6, 0.1, [](double x, double y) { return 0.1 * x + 0.03 * std::sin(3 * y); }, 0.01, 7);
  for (const double face : {2.0, 2.3}) {
    const auto deck = test::heightField(
        -2, 3, -1.5, 1.5, 0.1, [face](double x, double) { return 0.1 * x + face; }, 0.005, face > 2.1 ? 8 : 9);
    cloud.insert(cloud.end(), deck.begin(), deck.end());
  }
  const SurfelMap map = SurfelMap::build(cloud);
  ASSERT_EQ(map.pointCount(), cloud.size());
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hits = 0, misses = 0, near_ground_misses = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d half(0.05 + 0.6 * std::abs(unit(rng)), 0.05 + 0.4 * std::abs(unit(rng)),
                               0.02 + 0.5 * std::abs(unit(rng)));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    const double x = 4.5 * unit(rng), y = 4.5 * unit(rng), ground = 0.1 * x;
    if (k % 3 == 2) {  // any turn, anywhere from the ground to above the deck
      pose.linear() = Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized().toRotationMatrix();
      pose.translation() = Eigen::Vector3d(x, y, ground + 3.0 * std::abs(unit(rng)));
    } else {  // a body over the ground: yaw, tilted with the slope and up to 20 deg more, 0-0.3 m clear of it
      pose.linear() = (Eigen::AngleAxisd(3.2 * unit(rng), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(std::atan(0.1) + 0.35 * unit(rng), Eigen::Vector3d::UnitY()))
                          .toRotationMatrix();
      pose.translation() = Eigen::Vector3d(x, y, ground + half.z() + 0.3 * std::abs(unit(rng)));
    }
    // Every point: inside by more than 0.1 mm (a hit), or outside every face by more (a miss); a point within
    // rounding of a face leaves the pose out.
    bool inside = false, boundary = false;
    for (const Eigen::Vector3d& p : cloud) {
      const Eigen::Vector3d q = pose.inverse() * p;
      const double out = (q.cwiseAbs() - half).maxCoeff();
      inside = inside || out < -1e-4;
      boundary = boundary || std::abs(out) <= 1e-4;
    }
    if (boundary && !inside) continue;
    ASSERT_EQ(map.anyPointInBox(pose, half), inside) << "pose " << k;
    (inside ? hits : misses)++;
    // A miss whose bounding sphere (radius |half|) took in ground points: what the candidate window must skip.
    near_ground_misses += !inside && k % 3 != 2 && pose.translation().z() - half.norm() < ground;
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 500);
  EXPECT_GT(near_ground_misses, 300);
}

TEST(SurfelMap, TooFewNeighboursAreMarkedNeverNaN) {
  auto pts = test::flatPlane(2.0, 0.05);
  pts.emplace_back(10.0, 10.0, 0.0);  // isolated points far away
  pts.emplace_back(10.05, 10.0, 0.0);
  pts.emplace_back(-10.0, 10.0, 3.0);
  const SurfelMap map = SurfelMap::build(pts);
  EXPECT_EQ(map.stats().too_few_points, 2u);
  for (const Surfel& s : map.surfels()) {
    EXPECT_TRUE(std::isfinite(s.cost));
    EXPECT_TRUE(std::isfinite(s.tilt_deg) && std::isfinite(s.roughness_m));
    if (s.failed & kTooFewPoints) {
      EXPECT_FALSE(s.traversable());
      EXPECT_FLOAT_EQ(s.cost, 255.f);
    }
  }
}

void expectSameSurfels(const SurfelMap& a, const SurfelMap& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Surfel &x = a.surfel(i), &y = b.surfel(i);
    ASSERT_EQ(x.center, y.center) << i;
    ASSERT_EQ(x.normal, y.normal) << i;
    ASSERT_EQ(std::memcmp(&x.tilt_deg, &y.tilt_deg, 5 * sizeof(float)), 0) << i;
    ASSERT_EQ(x.num_neighbors, y.num_neighbors);
    ASSERT_EQ(x.failed, y.failed);
  }
}

TEST(SurfelMap, DeterministicWithOneAndTwoThreads) {
  const auto pts = hills();
  SurfelMapParams one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const SurfelMap a = SurfelMap::build(pts, one), b = SurfelMap::build(pts, two), c = SurfelMap::build(pts, two);
  expectSameSurfels(a, b);
  expectSameSurfels(b, c);
}

TEST(SurfelMap, ReportsProgressInOrderOnTheCallingThread) {
  // A plane of 40 000 surfels: several fitting slices. Phases in build order, fractions non-decreasing in
  // [0, 1] ending at 1, every call on this thread, and the same map as without a callback.
  const auto pts = test::flatPlane(20.0, 0.1);
  SurfelMapParams p;
  p.num_threads = 2;
  const std::vector<std::string> order = {"preprocessing", "gridding", "sampling", "fitting", "finalizing"};
  std::vector<std::pair<std::string, double>> calls;
  const auto caller = std::this_thread::get_id();
  bool other_thread = false;
  const SurfelMap with = SurfelMap::build(pts, p, [&](const char* phase, double f) {
    calls.emplace_back(phase, f);
    other_thread |= std::this_thread::get_id() != caller;
  });
  EXPECT_FALSE(other_thread);
  ASSERT_GE(calls.size(), 8u);
  std::size_t phase_index = 0, fitting_calls = 0;
  for (std::size_t k = 0; k < calls.size(); ++k) {
    const auto it = std::find(order.begin(), order.end(), calls[k].first);
    ASSERT_NE(it, order.end()) << calls[k].first;
    const std::size_t idx = static_cast<std::size_t>(it - order.begin());
    EXPECT_GE(idx, phase_index) << calls[k].first << " after " << order[phase_index];
    phase_index = idx;
    fitting_calls += calls[k].first == "fitting";
    EXPECT_GE(calls[k].second, 0.0);
    EXPECT_LE(calls[k].second, 1.0);
    if (k > 0) {
      EXPECT_GE(calls[k].second, calls[k - 1].second) << k;
    }
  }
  EXPECT_GE(fitting_calls, 5u);  // the long phase moves the bar
  EXPECT_EQ(calls.back().second, 1.0);
  expectSameSurfels(with, SurfelMap::build(pts, p));
}

TEST(SurfelMap, AHandedOverCloudGivesTheSameMapAndIsReleasedOnceGridded) {
  // The same map bit for bit as from a cloud the caller keeps, with and without preprocessing; the cloud is
  // empty after, its memory released; while the build reads it (preprocessing and gridding) it is untouched,
  // so a cloud the build rejects is left as it was.
  const std::vector<Eigen::Vector3d> pts = hills(6.0);
  for (const double leaf : {0.0, 0.15}) {
    SurfelMapParams params;
    params.preprocess.voxel_leaf_m = leaf;
    std::vector<Eigen::Vector3d> handed = pts;
    std::size_t size_while_gridding = 0;
    const SurfelMap a = SurfelMap::build(pts, params);
    const SurfelMap b = SurfelMap::build(std::move(handed), params, [&](const char* phase, double) {
      if (std::string(phase) == "gridding") size_while_gridding = handed.size();
    });
    expectSameSurfels(a, b);
    EXPECT_EQ(b.pointCount(), a.pointCount());
    EXPECT_EQ(size_while_gridding, pts.size());
    EXPECT_TRUE(handed.empty());
    EXPECT_EQ(handed.capacity(), 0u);  // released, not only cleared
  }
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 50; ++i) line.emplace_back(0.1 * i, 0.0, 0.0);  // collinear: no plane
  EXPECT_THROW(SurfelMap::build(std::move(line)), CloudError);
  EXPECT_EQ(line.size(), 50u);  // not taken: rejected before it was gridded
  std::vector<Eigen::Vector3d> nan(10, Eigen::Vector3d::Constant(std::nan("")));
  EXPECT_THROW(SurfelMap::build(std::move(nan)), CloudError);
  EXPECT_EQ(nan.size(), 10u);
  // A build that stops after gridding (here a cancelling progress callback) has released the cloud already.
  struct Cancelled {};
  std::vector<Eigen::Vector3d> cancelled = pts;
  EXPECT_THROW(SurfelMap::build(std::move(cancelled), {},
                                [](const char* phase, double) {
                                  if (std::string(phase) == "fitting") throw Cancelled{};
                                }),
               Cancelled);
  EXPECT_TRUE(cancelled.empty());
}

TEST(SurfelMap, AThrowingProgressCallbackCancelsTheBuild) {
  struct Cancelled {};
  const auto pts = test::flatPlane(20.0, 0.1);
  int calls_after_cancel = 0;
  bool cancelled = false;
  EXPECT_THROW(SurfelMap::build(pts, {},
                                [&](const char* phase, double) {
                                  if (cancelled) ++calls_after_cancel;
                                  if (std::string(phase) == "fitting") {
                                    cancelled = true;
                                    throw Cancelled{};
                                  }
                                }),
               Cancelled);
  EXPECT_EQ(calls_after_cancel, 0);
  EXPECT_GT(SurfelMap::build(pts).size(), 0u);  // nothing left behind: the next build is normal
}

TEST(SurfelMap, LargeCoordinatesGiveTheSameCritics) {
  const auto pts = hills(8.0);
  const Eigen::Vector3d utm(600000.0, 6600000.0, 120.0);
  std::vector<Eigen::Vector3d> far(pts);
  for (auto& p : far) p += utm;
  const SurfelMap a = SurfelMap::build(pts), b = SurfelMap::build(far);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Surfel &x = a.surfel(i), &y = b.surfel(i);
    ASSERT_NEAR((y.center - utm - x.center).norm(), 0.0, 1e-6);
    EXPECT_NEAR(x.tilt_deg, y.tilt_deg, 1e-3);
    EXPECT_NEAR(x.roughness_m, y.roughness_m, 1e-5);
    EXPECT_NEAR(x.height_diff_m, y.height_diff_m, 1e-5);
    EXPECT_NEAR(x.clearance_m, y.clearance_m, 1e-5);
    EXPECT_EQ(x.failed, y.failed);
  }
  // Queries in world coordinates work there too.
  const Eigen::Vector3d q = a.elevatedPosition(a.size() / 2);
  EXPECT_EQ(a.surfaceNear(q, 0.3).surfel, b.surfaceNear(q + utm, 0.3).surfel);
  EXPECT_NEAR(b.surfaceNear(q + utm, 0.3).position.z() - utm.z(), a.surfaceNear(q, 0.3).position.z(), 1e-4);
}

TEST(SurfelMap, SaveLoadRoundTripsAndFailedSaveKeepsTheOldFile) {
  const SurfelMap map = SurfelMap::build(roadUnderDeck());
  const std::string path = tmpPath("bridge.surfels");
  saveMap(map, path);
  const SurfelMap back = loadMap(path);
  expectSameSurfels(map, back);
  EXPECT_EQ(back.pointCount(), map.pointCount());
  EXPECT_EQ(back.stats().max_layers, 2u);
  EXPECT_EQ(back.layersAt(0.3, 0.4).size(), 2u);
  EXPECT_EQ(back.origin(), map.origin());
  const auto size_before = fs::file_size(path);
  // A save into a directory that does not exist fails and leaves no stray file.
  EXPECT_THROW(saveMap(map, tmpPath("no/such/dir/x.surfels")), IoError);
  // A save whose final rename fails (the target is a directory) throws and removes its temporary file.
  fs::create_directories(path + ".d");
  EXPECT_THROW(saveMap(map, path + ".d"), IoError);
  for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  // Saving a different map over the file replaces it whole; loading it gives that map.
  const SurfelMap small = SurfelMap::build(test::flatPlane(2.0));
  saveMap(small, path);
  EXPECT_NE(fs::file_size(path), size_before);
  expectSameSurfels(loadMap(path), small);
  EXPECT_NO_THROW(loadMap(path));
}

TEST(SurfelMap, MapChecksumIsXxh64AndMayBeFedPieceByPiece) {
  // The xxHash specification's reference values (seed 0); the last is long enough for the 32-byte stripes.
  const std::string text = "Nobody inspects the spammish repetition";
  EXPECT_EQ(detail::xxh64("", 0), 0xEF46DB3751D8E999ull);
  EXPECT_EQ(detail::xxh64("a", 1), 0xD24EC4F1A98C6E5Bull);
  EXPECT_EQ(detail::xxh64("abc", 3), 0x44BC2CF5AD770999ull);
  EXPECT_EQ(detail::xxh64(text.data(), text.size()), 0xFBCEA83C8A378BF1ull);
  // Any split of the bytes gives the digest of the whole (saveMap feeds it buffer by buffer).
  std::mt19937_64 rng(5);
  std::string bytes(3000, '\0');
  for (char& c : bytes) c = static_cast<char>(rng());
  for (int trial = 0; trial < 100; ++trial) {
    const std::size_t n = rng() % bytes.size();
    detail::Xxh64 h;
    for (std::size_t k = 0; k < n;) {
      const std::size_t piece = std::min<std::size_t>(n - k, rng() % 70);
      h.update(bytes.data() + k, piece);
      k += piece;
    }
    ASSERT_EQ(h.digest(), detail::xxh64(bytes.data(), n)) << n;
  }
}

TEST(SurfelMap, VersionTwoMapFilesWithTheirFnvChecksumStillLoad) {
  // Format version 3 changed only the checksum (FNV-1a 64 -> XXH64): a version-2 file loads as the same map;
  // a version-2 file with a version-3 checksum, or one byte changed, is refused.
  const SurfelMap map = SurfelMap::build(roadUnderDeck());
  const std::string path = tmpPath("v3.surfels");
  saveMap(map, path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::uint32_t version;
  std::memcpy(&version, &bytes[8], 4);
  ASSERT_EQ(version, 3u);
  std::uint64_t stored;
  std::memcpy(&stored, &bytes[bytes.size() - 8], 8);
  EXPECT_EQ(stored, detail::xxh64(bytes.data(), bytes.size() - 8));
  const auto write = [](const std::string& file, const std::string& b) {
    std::ofstream(file, std::ios::binary) << b;
    return file;
  };
  std::string v2 = bytes;
  version = 2;
  std::memcpy(&v2[8], &version, 4);
  const std::string v2_xxh = write(tmpPath("v2_xxh.surfels"), v2);  // the checksum of version 3's kind
  const std::uint64_t h = detail::fnv1a64(v2.data(), v2.size() - 8);
  std::memcpy(&v2[v2.size() - 8], &h, 8);
  const SurfelMap back = loadMap(write(tmpPath("v2.surfels"), v2));
  expectSameSurfels(map, back);
  EXPECT_EQ(back.pointCount(), map.pointCount());
  EXPECT_EQ(back.origin(), map.origin());
  try {
    loadMap(v2_xxh);
    ADD_FAILURE() << "a version-2 file with an XXH64 checksum loaded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  v2[v2.size() / 2] ^= 1;
  EXPECT_THROW(loadMap(write(tmpPath("v2_bad.surfels"), v2)), IoError);
}

TEST(SurfelMap, ExportsCostCloudAsPcdAndPly) {
  const SurfelMap map = SurfelMap::build(roadUnderDeck());
  for (const char* ext : {"pcd", "ply"}) {
    const std::string path = tmpPath(std::string("cost.") + ext);
    exportCostCloud(map, path);
    const auto pts = loadCloud(path);  // read back with PCL's readers
    ASSERT_EQ(pts.size(), map.size()) << ext;
    EXPECT_NEAR((pts[7] - map.surfel(7).center).norm(), 0.0, 1e-3) << ext;
  }
  EXPECT_THROW(exportCostCloud(map, tmpPath("cost.txt")), IoError);
  Surfel red;
  red.failed = kTiltFailed;
  EXPECT_EQ(costColor(red, 255.0), (Eigen::Matrix<std::uint8_t, 3, 1>(255, 0, 0)));
  Surfel green;
  EXPECT_EQ(costColor(green, 255.0)[0], 0);
  EXPECT_GT(costColor(green, 255.0)[1], 150);
}

TEST(SurfelMap, PreprocessingRemovesOutliersAndThinsTheCloud) {
  auto pts = test::flatPlane(3.0, 0.05);
  pts.emplace_back(0.0, 0.0, 2.0);  // a lone outlier floating above the ground
  SurfelMapParams params;
  params.preprocess.sor_k = 8;
  params.preprocess.voxel_leaf_m = 0.1;
  const SurfelMap map = SurfelMap::build(pts, params);
  EXPECT_LT(map.stats().points_used, pts.size() / 3);
  EXPECT_EQ(map.layersAt(0.0, 0.0).size(), 1u);
  SurfelMapParams plain;
  EXPECT_EQ(SurfelMap::build(pts, plain).stats().too_few_points, 1u);  // without SOR it is a surfel
}

}  // namespace
}  // namespace surfel_nav
