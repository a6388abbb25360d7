// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Every surface judged on its own points (README, "How it works"): decks scanned on both faces, ceilings,
// quantised clouds, and a step critic that means the same at any r_s.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>

#include "surfel_nav/io/map_io.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/map/traversability.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

using Cloud = std::vector<Eigen::Vector3d>;
constexpr double kNoise = 0.01;  // range noise of a lidar, on z
constexpr double kDeckTop = 2.5, kDeckHalf = 3.0, kFloorHalf = 6.0;

void append(Cloud& a, const Cloud& b) { a.insert(a.end(), b.begin(), b.end()); }

Cloud level(double half, double spacing, double z, std::uint64_t seed) {
  return test::heightField(
      -half, half, -half, half, spacing, [z](double, double) { return z; }, kNoise, seed);
}

/// The four vertical edge faces of the square deck, from z0 to z1, scanned at 0.05 m.
Cloud deckEdges(double z0, double z1) {
  Cloud pts;
  for (double t = -kDeckHalf; t <= kDeckHalf + 1e-9; t += 0.05)
    for (double z = z0; z <= z1 + 1e-9; z += 0.05)
      for (const double side : {-kDeckHalf, kDeckHalf}) {
        pts.emplace_back(side, t, z);
        pts.emplace_back(t, side, z);
      }
  return pts;
}

/// A floor (z = 0, |x|, |y| <= 6) under a square deck (|x|, |y| <= 3, top z = 2.5) `thickness` thick. The
/// top is scanned from above (0.05 m); with `underside`, the underside too, from below (0.1 m: further from
/// the sensor), and the edge faces.
Cloud deckOverFloor(double thickness, bool underside, bool floor = true) {
  Cloud pts = level(kDeckHalf, 0.05, kDeckTop, 11);
  if (underside) {
    append(pts, level(kDeckHalf, 0.1, kDeckTop - thickness, 12));
    append(pts, deckEdges(kDeckTop - thickness, kDeckTop));
  }
  if (floor) append(pts, level(kFloorHalf, 0.05, 0.0, 13));
  return pts;
}

/// The surfel whose centre is nearest (x, y, z): a centre on a face, never one on the face below it.
const Surfel& surfelOn(const SurfelMap& map, double x, double y, double z) {
  const Surfel* best = nullptr;
  double best_d = 0.3;
  for (const Surfel& s : map.surfels()) {
    const double d = (s.center - Eigen::Vector3d(x, y, z)).norm();
    if (d < best_d) {
      best_d = d;
      best = &s;
    }
  }
  if (!best) throw std::runtime_error("no surfel centre near the query");
  return *best;
}

struct Summary {
  std::size_t surfels = 0;
  double traversable = 0.0;  // fraction
  double median_cost = 0.0;  // of the traversable ones
};

/// Surfels whose centre is within 0.1 m of height z and |x|, |y| <= half.
Summary summarise(const SurfelMap& map, double z, double half) {
  Summary s;
  std::vector<double> costs;
  std::size_t trav = 0;
  for (const Surfel& sf : map.surfels()) {
    const Eigen::Vector3d& c = sf.center;
    if (std::abs(c.z() - z) > 0.1 || std::abs(c.x()) > half || std::abs(c.y()) > half) continue;
    ++s.surfels;
    if (sf.traversable()) {
      ++trav;
      costs.push_back(sf.cost);
    }
  }
  if (s.surfels) s.traversable = static_cast<double>(trav) / static_cast<double>(s.surfels);
  if (!costs.empty()) {
    std::nth_element(costs.begin(), costs.begin() + costs.size() / 2, costs.end());
    s.median_cost = costs[costs.size() / 2];
  }
  return s;
}

// Interior of the deck: at least r_s from its edges, so that no neighbourhood sees the edge.
constexpr double kDeckInterior = kDeckHalf - 0.7;
constexpr double kFloorInterior = kFloorHalf - 0.7;

class SlabScannedOnBothFaces : public ::testing::TestWithParam<double> {};

TEST_P(SlabScannedOnBothFaces, TopIsAFloorUndersideIsNotFloorBelowUnchanged) {
  const double t = GetParam();
  const SurfelMap both = SurfelMap::build(deckOverFloor(t, true));
  const SurfelMap above = SurfelMap::build(deckOverFloor(t, false));
  const SurfelMap floor_only = SurfelMap::build(level(kFloorHalf, 0.05, 0.0, 13));

  const Summary top = summarise(both, kDeckTop, kDeckInterior), top_ref = summarise(above, kDeckTop, kDeckInterior);
  ASSERT_GT(top.surfels, 500u);
  EXPECT_GE(top.traversable, 0.95) << "slab " << t << " m";
  EXPECT_GE(top_ref.traversable, 0.95);
  EXPECT_NEAR(top.median_cost, top_ref.median_cost, 0.1 * top_ref.median_cost) << "slab " << t << " m";

  // The underside is a ceiling: every one of its surfels non-traversable, for want of headroom.
  std::size_t underside = 0;
  for (const Surfel& s : both.surfels()) {
    const Eigen::Vector3d& c = s.center;
    if (std::abs(c.z() - (kDeckTop - t)) > 0.03 || c.head<2>().cwiseAbs().maxCoeff() > kDeckInterior) continue;
    ++underside;
    EXPECT_FALSE(s.traversable()) << "underside surfel at " << c.transpose();
    EXPECT_TRUE(s.failed & kNoHeadroom) << CostCritics::describe(s.failed) << " at " << c.transpose();
    EXPECT_NEAR(s.headroom_m, t, 0.07);  // from a noisy centre to the lowest noisy point of the top face
  }
  EXPECT_GT(underside, 100u);

  const Summary floor = summarise(both, 0.0, kFloorInterior), floor_ref = summarise(floor_only, 0.0, kFloorInterior);
  EXPECT_NEAR(floor.traversable, floor_ref.traversable, 0.02);
}

INSTANTIATE_TEST_SUITE_P(Thicknesses, SlabScannedOnBothFaces, ::testing::Values(0.15, 0.2, 0.3, 0.5),
                         [](const auto& info) {
                           return "t" + std::to_string(static_cast<int>(info.param * 100)) + "cm";
                         });

TEST(Ceilings, ASlabThickerThanRsHasNoHeadroomUnderneath) {
  // 0.8 m thick: from the underside the top face is beyond r_s (0.6 m), so no critic sees it; only the
  // headroom does.
  const SurfelMap map = SurfelMap::build(deckOverFloor(0.8, true));
  const Surfel& s = surfelOn(map, 0.5, 0.5, kDeckTop - 0.8);
  EXPECT_EQ(s.failed, kNoHeadroom) << CostCritics::describe(s.failed);
  EXPECT_EQ(CostCritics::describe(s.failed), "no headroom");
  EXPECT_FLOAT_EQ(s.cost, static_cast<float>(map.params().critics.max_cost));
}

TEST(Ceilings, ALowRoofIsJudgedByTheRobotsHeight) {
  // A tunnel: floor z = 0, a flat roof 0.8 m above it (scanned from below), a robot of 1.0 m and one of 0.5 m.
  Cloud pts = level(4.0, 0.05, 0.0, 21);
  append(pts, test::heightField(
                  -4, 4, -1.5, 1.5, 0.1, [](double, double) { return 0.8; }, kNoise, 22));
  auto map = std::make_shared<const SurfelMap>(SurfelMap::build(pts));
  const Surfel& under = test::surfelAt(*map, 0.0, 0.0, 0.0);
  EXPECT_NEAR(under.headroom_m, 0.8, 0.05);
  EXPECT_TRUE(under.failed & kNoHeadroom);  // the map's own judgement: min_headroom_m = 1 m
  const Surfel& open = test::surfelAt(*map, 0.0, 3.0, 0.0);
  EXPECT_TRUE(open.traversable()) << CostCritics::describe(open.failed);
  EXPECT_FLOAT_EQ(open.headroom_m, static_cast<float>(map->params().headroomSearch()));

  const std::uint32_t i =
      static_cast<std::uint32_t>(map->surfaceNear(under.center + Eigen::Vector3d(0, 0, 0.2), 0.3).surfel);
  RobotModel tall, low;
  low.height_m = 0.5;
  EXPECT_EQ(Traversability(map, tall).failed(i), kNoHeadroom);
  EXPECT_TRUE(Traversability(map, low).traversable(i));

  // The planner refuses a start under the roof, saying why.
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  PlannerOptions near;
  near.snap_tolerance_m = 0.3;  // the roof's own face, 0.8 m up, is not where the start is
  SurfelPlanner planner(map, tall, near);
  test::expectThrowsWith<PlanningError>(
      "a start under a 0.8 m roof for a 1 m robot",
      [&] { planner.plan(Eigen::Vector4d(0.0, 0.0, 0.0, 0.0), Eigen::Vector4d(0.0, 3.5, 0.0, 0.0)); }, {"no headroom"});

  RobotModel giant;
  giant.height_m = 2.5;  // taller than the map measured (headroomSearch, 2 m)
  EXPECT_THROW(Traversability(map, giant), ParameterError);
}

TEST(Ceilings, AStepIsNotACeiling) {
  // Steps 0.12 m and 0.3 m high with no riser points (a gap in z within the columns its edge crosses), the
  // edge placed across the point grid's columns: the upper level is beside the lower one, not over it.
  for (const double h : {0.12, 0.3}) {
    const auto f = [h](double x, double y) { return x >= 0.05 + 0.3 * y ? h : 0.0; };
    const SurfelMap map = SurfelMap::build(test::heightField(-3, 3, -3, 3, 0.05, f, kNoise, 51));
    std::size_t flagged = 0;
    for (const Surfel& s : map.surfels()) flagged += (s.failed & kNoHeadroom) ? 1 : 0;
    EXPECT_EQ(flagged, 0u) << "step " << h;
  }
}

TEST(SurfaceLayers, AKerbOnADeckIsStillSeenWithItsUndersideBelow) {
  // A kerb h high and 0.3 m wide across the deck at x in [1.0, 1.3]; the surfel at x = 0.7 sees it within r_s.
  for (const double h : {0.12, 0.25}) {
    for (const bool underside : {false, true}) {
      Cloud pts = deckOverFloor(0.3, underside, false);
      for (auto& p : pts)
        if (std::abs(p.z() - kDeckTop) < 0.1 && p.x() >= 1.0 && p.x() <= 1.3) p.z() += h;
      for (double y = -kDeckHalf; y <= kDeckHalf; y += 0.05)  // its faces
        for (double z = kDeckTop; z <= kDeckTop + h; z += 0.03) {
          pts.emplace_back(1.0, y, z);
          pts.emplace_back(1.3, y, z);
        }
      const SurfelMap map = SurfelMap::build(pts);
      const Surfel& s = surfelOn(map, 0.7, 0.0, kDeckTop);
      // Both critics are h plus the spread of the range noise (1 cm) of the two levels.
      EXPECT_NEAR(s.clearance_m, h + 0.02, 0.03) << h << " underside " << underside;
      EXPECT_NEAR(s.height_diff_m, h + 0.04, 0.04) << h << " underside " << underside;
      EXPECT_EQ((s.failed & kClearanceFailed) != 0, h > map.params().critics.clearance_m.max) << h;
    }
  }
}

TEST(SurfaceLayers, ADropOffBesideADeckIsStillSeen) {
  // A loading dock: a platform 0.4 m high (top and front face scanned) on a floor; the floor beyond its edge
  // at x = 0 has no surface above it, so it stays in the neighbourhood of the top surfels near the edge.
  Cloud pts = test::heightField(
      -4, 0, -3, 3, 0.05, [](double, double) { return 0.4; }, kNoise, 31);
  append(pts, test::heightField(
                  0.05, 4, -3, 3, 0.05, [](double, double) { return 0.0; }, kNoise, 32));
  for (double y = -3; y <= 3; y += 0.05)
    for (double z = 0.0; z <= 0.4; z += 0.05) pts.emplace_back(0.0, y, z);
  const SurfelMap map = SurfelMap::build(pts);
  const Surfel& s = surfelOn(map, -0.3, 0.0, 0.4);
  EXPECT_GT(s.height_diff_m, 0.35);
  EXPECT_LT(s.height_diff_m, 0.45);
}

// --- Quantised clouds: SLAM maps stored on a voxel or height grid ---------------------------------------

Cloud ramp(double deg) {
  const double g = std::tan(test::rad(deg));
  return test::heightField(
      -6, 6, -6, 6, 0.04, [g](double x, double) { return g * x; }, 0.005, 41);
}

Cloud quantiseZ(Cloud pts, double q) {
  for (auto& p : pts) p.z() = std::round(p.z() / q) * q;
  return pts;
}

/// One point per occupied voxel of side `leaf`, at the voxel's centre (a cloud stored as a voxel grid).
Cloud voxelCentres(const Cloud& pts, double leaf) {
  std::set<std::array<long, 3>> keys;
  for (const auto& p : pts)
    keys.insert({std::lround(std::floor(p.x() / leaf)), std::lround(std::floor(p.y() / leaf)),
                 std::lround(std::floor(p.z() / leaf))});
  Cloud out;
  for (const auto& k : keys) out.emplace_back((k[0] + 0.5) * leaf, (k[1] + 0.5) * leaf, (k[2] + 0.5) * leaf);
  return out;
}

struct RampStats {
  double median_tilt = 0.0;
  double traversable = 0.0;
  double within_2deg = 0.0;  ///< fraction of surfels whose tilt is within 2 deg of the ramp's
  double height_p95 = 0.0;   ///< 95th percentile of |centre z - ramp height| over the centres [m]
};

RampStats rampStats(const SurfelMap& map, double ramp_deg) {
  std::vector<double> tilts;
  std::vector<double> height_errors;
  std::size_t n = 0, trav = 0, close = 0;
  for (const Surfel& s : map.surfels()) {
    if (s.center.head<2>().cwiseAbs().maxCoeff() > 4.5) continue;
    ++n;
    height_errors.push_back(std::abs(s.center.z() - std::tan(test::rad(ramp_deg)) * s.center.x()));
    trav += s.traversable();
    close += std::abs(s.tilt_deg - ramp_deg) <= 2.0;
    tilts.push_back(s.tilt_deg);
  }
  std::nth_element(tilts.begin(), tilts.begin() + tilts.size() / 2, tilts.end());
  const double count = static_cast<double>(n);
  const std::size_t p95 = height_errors.size() * 95 / 100;
  std::nth_element(height_errors.begin(), height_errors.begin() + p95, height_errors.end());
  return {tilts[tilts.size() / 2], static_cast<double>(trav) / count, static_cast<double>(close) / count,
          height_errors[p95]};
}

class QuantisedRamp : public ::testing::TestWithParam<double> {};

TEST_P(QuantisedRamp, StaysTraversableWithItsTilt) {
  const double deg = GetParam();
  const Cloud smooth = ramp(deg);
  const RampStats ref = rampStats(SurfelMap::build(smooth), deg);
  EXPECT_NEAR(ref.median_tilt, deg, 0.5);
  EXPECT_GT(ref.traversable, 0.95);

  struct Variant {
    const char* name;
    SurfelMap map;
  };
  SurfelMapParams voxel01, voxel02;
  voxel01.preprocess.voxel_leaf_m = 0.1;  // PCL VoxelGrid: the centroid of each voxel
  voxel02.preprocess.voxel_leaf_m = 0.2;
  std::vector<Variant> variants;
  variants.push_back({"voxel grid 0.1 m", SurfelMap::build(smooth, voxel01)});
  variants.push_back({"voxel grid 0.2 m", SurfelMap::build(smooth, voxel02)});
  variants.push_back({"z quantised 0.2 m", SurfelMap::build(quantiseZ(smooth, 0.2))});
  variants.push_back({"voxel centres 0.2 m", SurfelMap::build(voxelCentres(smooth, 0.2))});
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const Variant& v = variants[k];
    const RampStats st = rampStats(v.map, deg);
    // Voxel centroids keep the ramp's tilt; on a height lattice the plane is taken over 9 steps (fitOnLattice;
    // over r_s alone, 5 deg read 2.3 and 10 deg 12.6-13.0).
    EXPECT_NEAR(st.median_tilt, ref.median_tilt, 2.0) << v.name << ", ramp " << deg << " deg";
    EXPECT_GE(st.within_2deg, 0.95) << v.name << ", ramp " << deg << " deg";
    // The centres lie on the ramp, not on its terraces (those would put the 95th percentile near q/2 = 0.1 m).
    EXPECT_LT(st.height_p95, 0.02) << v.name << ", ramp " << deg << " deg";
    EXPECT_NEAR(st.traversable, ref.traversable, 0.05) << v.name << ", ramp " << deg << " deg";
  }
  EXPECT_NEAR(variants[2].map.stats().z_quantum_m, 0.2, 1e-4);
  EXPECT_NEAR(variants[3].map.stats().z_quantum_m, 0.2, 1e-4);
  EXPECT_EQ(variants[0].map.stats().z_quantum_m, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Gradients, QuantisedRamp, ::testing::Values(5.0, 10.0, 15.0),
                         [](const auto& info) { return "deg" + std::to_string(static_cast<int>(info.param)); });

TEST(SurfaceLayers, QuantumIsNotDetectedOnALevelledScene) {
  // Three exact heights (no noise) are not a height grid: a lattice needs most of its levels occupied.
  Cloud pts = level(3.0, 0.05, 0.0, 0);
  for (auto& p : pts)
    if (p.x() > 1.0) p.z() = p.x() > 2.0 ? 3.0 : 0.5;
  EXPECT_EQ(SurfelMap::build(pts).stats().z_quantum_m, 0.0);
}

// --- The step critic at any r_s -----------------------------------------------------------------------

TEST(HeightDiff, APlainSlopeHasNoStepAtAnyRadius) {
  const double deg = 10.0;
  const Cloud pts = ramp(deg);
  for (const double rs : {0.6, 1.4}) {
    SurfelMapParams p;
    p.neighbor_radius_m = rs;
    const SurfelMap step_map = SurfelMap::build(pts, p);
    const Surfel& s = test::surfelAt(step_map, 0.3, 0.2, std::tan(test::rad(deg)) * 0.3);
    EXPECT_LT(s.height_diff_m, 0.04) << "r_s " << rs;  // the spread of the 5 mm range noise, about 7 sigma
    // The paper's eq. 4 (z range) counts the slope: about 2 r_s tan(10 deg), capped by the sphere.
    p.height_diff = HeightDiff::ZRange;
    const SurfelMap range_map = SurfelMap::build(pts, p);
    const Surfel& z = test::surfelAt(range_map, 0.3, 0.2, std::tan(test::rad(deg)) * 0.3);
    EXPECT_NEAR(z.height_diff_m, 2 * rs * std::sin(test::rad(deg)), 0.05 * rs) << "r_s " << rs;
  }
}

TEST(HeightDiff, AStepIsAStepAtAnyRadius) {
  const double h = 0.12;
  const auto f = [&](double x, double) { return x >= 0.0 ? h : 0.0; };
  const Cloud pts = test::heightField(-4, 4, -4, 4, 0.05, f);
  for (const double rs : {0.6, 1.2}) {
    SurfelMapParams p;
    p.neighbor_radius_m = rs;
    const SurfelMap map = SurfelMap::build(pts, p);
    // Every surfel 0.3 m and 0.5 m from the step, on either level. A plane tilted across the step catches more
    // inliers than the level the surfel stands on (at r_s 1.2 m, ~88 % of the disc against ~66 %), which
    // RANSAC by inlier count preferred for 37 of these 104 surfels; MSAC's cost prefers the level (the tilted
    // plane's inliers sit all across its band).
    for (const double band : {-0.5, -0.3, 0.3, 0.5}) {
      int total = 0, measured = 0;
      for (const Surfel& s : map.surfels()) {
        if (std::abs(s.center.y()) > 2.5 || std::abs(s.center.x() - band) > 0.06) continue;
        if ((band > 0) != (s.center.z() > 0.5 * h)) continue;  // on the level of its side
        ++total;
        measured += std::abs(s.height_diff_m - h) <= 0.02;
      }
      EXPECT_GE(total, 20) << "r_s " << rs << " band " << band;
      EXPECT_GE(measured, total - 1) << "r_s " << rs << ", " << measured << " of the " << total
                                     << " surfels at x = " << band << " measure the step within 2 cm";
    }
  }
}

// --- Determinism and persistence of the layer rules ---------------------------------------------------

std::string bytesOf(const SurfelMap& map, const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  saveMap(map, path);
  std::ifstream in(path, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  return b;
}

TEST(SurfaceLayers, SlabMapsAreIdenticalWithOneAndTwoThreadsAndSurviveSaveLoad) {
  const Cloud pts = deckOverFloor(0.2, true);
  SurfelMapParams one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const SurfelMap a = SurfelMap::build(pts, one), b = SurfelMap::build(pts, two);
  const std::string bytes = bytesOf(a, "slab1.surfels");
  EXPECT_EQ(bytes, bytesOf(b, "slab2.surfels"));
  const std::string path = ::testing::TempDir() + "slab.surfels";
  saveMap(a, path);
  const SurfelMap loaded = loadMap(path);
  std::remove(path.c_str());
  ASSERT_EQ(loaded.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(loaded.surfel(i).headroom_m, a.surfel(i).headroom_m);
    ASSERT_EQ(loaded.surfel(i).failed, a.surfel(i).failed);
  }
  EXPECT_EQ(loaded.params().layer_gap_m, a.params().layer_gap_m);
  EXPECT_EQ(loaded.params().height_diff, a.params().height_diff);
}

}  // namespace
}  // namespace surfel_nav
