// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The multi-level scenes' geometry, checked analytically on their points: both faces of every slab at the real
// thickness with nothing between, gradients measured from the points, the footbridge as the only crossing, the
// spiral's turn spacing, determinism, queries standing on the surface; the public voxel filter and z quantisation;
// and surfel_nav_scene --voxel / --quantize-z as a user runs it.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/map/preprocess.hpp"
#include "surfel_nav/scenes/scenes.hpp"
#include "tool_run.hpp"

namespace {

using namespace surfel_nav;
using Points = std::vector<Eigen::Vector3d>;
constexpr double kPi = 3.14159265358979323846;

const Scene& scene(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, makeScene(name)).first;
  return it->second;
}

/// z values of the points within horizontal distance r of (x, y), sorted.
std::vector<double> column(const Points& pts, double x, double y, double r) {
  std::vector<double> z;
  for (const auto& p : pts)
    if (std::hypot(p.x() - x, p.y() - y) <= r) z.push_back(p.z());
  std::sort(z.begin(), z.end());
  return z;
}

std::size_t countIn(const std::vector<double>& z, double lo, double hi) {
  return static_cast<std::size_t>(std::count_if(z.begin(), z.end(), [&](double v) { return v > lo && v < hi; }));
}

/// Expects a slab at (x, y): points at its top and its underside (+-0.04 m of noise) and none strictly between.
void expectSlab(const Points& pts, double x, double y, double top, double under, const std::string& what) {
  SCOPED_TRACE(what);
  const std::vector<double> z = column(pts, x, y, 0.3);  // the underside is sampled at 0.3 m
  EXPECT_GT(countIn(z, top - 0.04, top + 0.04), 0u) << "no top at " << top;
  EXPECT_GT(countIn(z, under - 0.04, under + 0.04), 0u) << "no underside at " << under;
  EXPECT_EQ(countIn(z, under + 0.08, top - 0.08), 0u) << "points inside the slab";  // 0.3 m wide: slope, noise
}

/// Least-squares slope of the highest point per 0.5 m bin of `along` (a function of the point) over [a, b), a and b
/// multiples of 0.5 (whole bins only).
double topSlope(const Points& pts, const std::function<bool(const Eigen::Vector3d&)>& in,
                const std::function<double(const Eigen::Vector3d&)>& along, double a, double b) {
  std::map<long, std::pair<double, double>> top;  // bin -> (along, max z)
  for (const auto& p : pts) {
    if (!in(p)) continue;
    const double u = along(p);
    if (u < a || u >= b) continue;
    const long bin = static_cast<long>(std::floor(u / 0.5));
    auto it = top.find(bin);
    if (it == top.end() || p.z() > it->second.second) top[bin] = {u, p.z()};
  }
  double su = 0, sz = 0, suu = 0, suz = 0;
  const double n = static_cast<double>(top.size());
  for (const auto& [bin, v] : top) {
    su += v.first;
    sz += v.second;
    suu += v.first * v.first;
    suz += v.first * v.second;
  }
  EXPECT_GT(n, 10.0);
  return (n * suz - su * sz) / (n * suu - su * su);
}

const std::vector<std::string> kNewScenes = {"car_park", "footbridge", "gallery", "spiral"};

TEST(Scenes, NewScenesAreListedDeterministicAndUnderOnePointFiveMillionPoints) {
  const std::vector<std::string> names = sceneNames();
  for (const std::string& name : kNewScenes) {
    SCOPED_TRACE(name);
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end());
    const Scene& a = scene(name);
    const Scene again = makeScene(name);
    EXPECT_EQ(a.points, again.points);
    EXPECT_EQ(a.name, name);
    EXPECT_FALSE(a.description.empty());
    EXPECT_GT(a.points.size(), 50000u);
    EXPECT_LT(a.points.size(), 1500000u);
    const Scene other = makeScene(name, 2);
    ASSERT_EQ(other.points.size(), a.points.size());  // the seed drives only the noise
    EXPECT_NE(other.points, a.points);
    for (const auto& p : a.points) ASSERT_TRUE(p.allFinite());
  }
}

// Every query stands on the cloud: points within 0.15 m of it horizontally, at or up to 0.15 m below it; the
// solvable ones also have the robot's 1 m of headroom (no point 0.2-1.0 m above the pose within 0.3 m).
TEST(Scenes, QueriesStandOnTheSurfaceWithHeadroom) {
  for (const std::string& name : kNewScenes) {
    const Scene& s = scene(name);
    EXPECT_GE(s.queries.size(), 3u) << name;
    bool any_unsolvable = false;
    for (const SceneQuery& q : s.queries) {
      any_unsolvable |= !q.solvable;
      EXPECT_FALSE(q.why.empty());
      EXPECT_EQ(q.why.find('\n'), std::string::npos);
      for (const Eigen::Vector4d& pose : {q.start, q.goal}) {
        SCOPED_TRACE(name + " " + q.name + " at " + std::to_string(pose.x()) + "," + std::to_string(pose.y()) + "," +
                     std::to_string(pose.z()));
        const std::vector<double> z = column(s.points, pose.x(), pose.y(), 0.15);
        EXPECT_GT(countIn(z, pose.z() - 0.15, pose.z() + 0.03), 0u);
        if (q.solvable) {
          EXPECT_EQ(countIn(column(s.points, pose.x(), pose.y(), 0.3), pose.z() + 0.2, pose.z() + 1.0), 0u);
        }
      }
    }
    EXPECT_TRUE(any_unsolvable || name == "spiral") << name;
  }
}

TEST(Scenes, CarParkDeckRampColumnsAndCars) {
  const Points& pts = scene("car_park").points;
  // The deck: top 3.0, underside 2.75, and under it the floor, nothing between 0 and 2.75.
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{-12, -4}, {4, 4}, {12, -10}, {-19.5, 11.5}}) {
    expectSlab(pts, x, y, 3.0, 2.75, "deck at " + std::to_string(x) + "," + std::to_string(y));
    const std::vector<double> z = column(pts, x, y, 0.3);
    EXPECT_GT(countIn(z, -0.04, 0.04), 0u);
    EXPECT_EQ(countIn(z, 0.05, 2.70), 0u);
    EXPECT_EQ(countIn(z, 3.05, 10.0), 0u);
  }
  // The ramp: 12 % +- 0.5 % from its top points, rising westwards from the ground at x = 45 to the deck at x = 20.
  const double slope = topSlope(
      pts, [](const Eigen::Vector3d& p) { return p.y() > -11.5 && p.y() < -9.0; },
      [](const Eigen::Vector3d& p) { return p.x(); }, 20.5, 44.5);
  EXPECT_NEAR(slope, -0.12, 0.005);
  // Suspended part: both faces 0.25 m apart, the ground beneath; the fill beyond x = 34.58 has no ground under it.
  expectSlab(pts, 27.0, -10.25, 0.12 * 18.0, 0.12 * 18.0 - 0.25, "ramp at x = 27");
  EXPECT_GT(countIn(column(pts, 27.0, -10.25, 0.3), -0.04, 0.04), 0u);
  const std::vector<double> fill = column(pts, 40.0, -10.25, 0.3);
  EXPECT_EQ(countIn(fill, -0.04, 0.04), 0u);
  EXPECT_GT(countIn(fill, 0.6 - 0.04, 0.6 + 0.04), 0u);
  // Parapets 1 m above the deck edge and the ramp's sides; none across the ramp's mouth at x = 20.
  EXPECT_GT(countIn(column(pts, 0.0, 12.0, 0.1), 3.3, 3.9), 0u);
  EXPECT_GT(countIn(column(pts, 30.0, -8.5, 0.1), 1.8 + 0.2, 1.8 + 0.9), 0u);
  EXPECT_EQ(countIn(column(pts, 20.0, -10.25, 0.6), 3.1, 4.0), 0u);
  // A column (0.45 m square at (0, 0)) from the floor to the underside: faces, no floor inside.
  EXPECT_GT(countIn(column(pts, 0.225, 0.0, 0.1), 0.2, 2.6), 5u);
  EXPECT_EQ(countIn(column(pts, 0.0, 0.0, 0.2), -1.0, 2.9), 0u);
  // A parked car on the deck: roof 1.5 m above it.
  EXPECT_GT(countIn(column(pts, -4.0, 6.0, 0.15), 4.5 - 0.04, 4.5 + 0.04), 0u);
}

TEST(Scenes, FootbridgeIsTheOnlyCrossingAndScannedOnBothFaces) {
  const Points& pts = scene("footbridge").points;
  // Above z = -1 over the gorge, only the bridge (deck and railings, |y| <= 1.25).
  std::set<long> spans;
  for (const auto& p : pts)
    if (std::abs(p.x()) < 4.9 && p.z() > -1.0) {
      ASSERT_LE(std::abs(p.y()), 1.3) << p.transpose();
      spans.insert(static_cast<long>(std::floor(p.x())));
    }
  EXPECT_EQ(spans.size(), 10u);  // every metre of the span
  // Deck: top 0, underside -0.35, the gorge floor 5.65 m below the underside, nothing between.
  for (const double x : {-4.0, 0.0, 3.5}) {
    expectSlab(pts, x, 0.0, 0.0, -0.35, "deck at x = " + std::to_string(x));
    const std::vector<double> z = column(pts, x, 0.0, 0.3);
    EXPECT_GT(countIn(z, -6.04, -5.96), 0u);
    EXPECT_EQ(countIn(z, -5.95, -0.40), 0u);
  }
  // Vertical rock walls at x = +-5 from the floor to the plateaus; the floor elsewhere has nothing above it.
  for (const double side : {-5.0, 5.0}) EXPECT_GT(countIn(column(pts, side, 15.0, 0.15), -5.9, -0.1), 20u);
  EXPECT_EQ(countIn(column(pts, 0.0, 15.0, 0.5), -5.95, 10.0), 0u);
  // Railings: a handrail at 1.0-1.1 m on both sides, the 2.3 m between them clear.
  for (const double side : {-1.2, 1.2}) EXPECT_GT(countIn(column(pts, 0.3, side, 0.05), 0.95, 1.15), 0u);
  for (const auto& p : pts)
    if (std::abs(p.x()) < 4.9 && std::abs(p.y()) < 1.1) {
      ASSERT_LT(p.z(), 0.05) << p.transpose();
    }
}

TEST(Scenes, GalleryRampStairsSlabAndTables) {
  const Points& pts = scene("gallery").points;
  // Gallery slab (top 5.0, underside 4.7) over the floor, on all three arms.
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{0, 8}, {-13, 0}, {13, -6}}) {
    expectSlab(pts, x, y, 5.0, 4.7, "gallery at " + std::to_string(x) + "," + std::to_string(y));
    EXPECT_EQ(countIn(column(pts, x, y, 0.3), 0.05, 4.65), 0u);
  }
  // The two flights: 12 % each (flight 1 falls eastwards to the floor at x = 11, flight 2 rises to 5.0 at x = 11).
  const auto in_band = [](double y0, double y1) {
    return [=](const Eigen::Vector3d& p) { return p.y() > y0 && p.y() < y1; };
  };
  const auto along_x = [](const Eigen::Vector3d& p) { return p.x(); };
  EXPECT_NEAR(topSlope(pts, in_band(-9.6, -8.4), along_x, -9.5, 10.5), -0.12, 0.005);
  EXPECT_NEAR(topSlope(pts, in_band(-7.1, -5.9), along_x, -9.5, 10.5), 0.12, 0.005);
  expectSlab(pts, -5.0, -6.5, 5.0 - 0.12 * 16.0, 5.0 - 0.12 * 16.0 - 0.3, "flight 2 at x = -5");
  expectSlab(pts, -5.0, -9.0, 0.12 * 16.0, 0.12 * 16.0 - 0.3, "flight 1 at x = -5");
  expectSlab(pts, -11.5, -7.75, 2.5, 2.2, "landing");
  // The staircase: risers of 5/29 = 0.172 m (over the 0.15 m step limit) every 0.28 m.
  const double riser = 5.0 / 29.0;
  for (int k = 0; k < 28; ++k) {
    const double y = -1.84 + 0.28 * k + 0.14;  // mid-tread
    const std::vector<double> z = column(pts, 0.0, y, 0.1);
    EXPECT_GT(countIn(z, (k + 1) * riser - 0.04, (k + 1) * riser + 0.04), 0u) << "tread " << k;
  }
  EXPECT_GT(riser, 0.15);
  // A table: top 0.75 and underside 0.71 over the floor, open beneath.
  const std::vector<double> t = column(pts, -6.0, 2.0, 0.3);
  EXPECT_GT(countIn(t, 0.73, 0.77), 0u);
  EXPECT_GT(countIn(t, 0.69, 0.725), 0u);
  EXPECT_GT(countIn(t, -0.04, 0.04), 0u);
  EXPECT_EQ(countIn(t, 0.05, 0.68), 0u);
  // 8 m walls round the hall.
  EXPECT_GT(countIn(column(pts, -15.0, -8.0, 0.05), 7.0, 8.0), 0u);
}

TEST(Scenes, SpiralTurnsAreOnePitchApartAndTheRampIsTheOnlyWayUp) {
  const Points& pts = scene("spiral").points;
  // At angles past the fill, three turns 4.0 m apart at the same x, y, each with its underside 0.3 m below, and
  // the ground beneath; nothing else in between.
  for (const double deg : {130.0, 200.0, 270.0, 340.0}) {
    const double t = deg * kPi / 180.0;
    for (const double r : {6.5, 7.5, 8.5}) {
      const double x = r * std::cos(t), y = r * std::sin(t);
      const double z0 = 4.0 * t / (2.0 * kPi);
      const std::vector<double> z = column(pts, x, y, 0.3);
      EXPECT_GT(countIn(z, -0.04, 0.04), 0u);
      for (int k = 0; k < 3; ++k)
        expectSlab(pts, x, y, z0 + 4.0 * k, z0 + 4.0 * k - 0.3,
                   "turn " + std::to_string(k) + " at " + std::to_string(deg) + " deg");
      EXPECT_EQ(countIn(z, 0.05, z0 - 0.35), 0u);
      for (int k = 0; k < 2; ++k) EXPECT_EQ(countIn(z, z0 + 4.0 * k + 0.05, z0 + 4.0 * (k + 1) - 0.35), 0u);
      // The top points of consecutive turns, measured, are 4.0 m apart.
      std::vector<double> tops;
      for (int k = 0; k < 3; ++k) {
        const double zk = z0 + 4.0 * k;
        double best = -1e9;
        for (double v : z)
          if (v > zk - 0.05 && v < zk + 0.05) best = std::max(best, v);
        tops.push_back(best);
      }
      EXPECT_NEAR(tops[1] - tops[0], 4.0, 0.06);
      EXPECT_NEAR(tops[2] - tops[1], 4.0, 0.06);
    }
  }
  // Gradient along the centre line (r = 7.5) measured from the points: 4 / (2 pi 7.5) = 8.49 %, within 8-12 %.
  const double slope = topSlope(
      pts,
      [](const Eigen::Vector3d& p) {
        const double r = std::hypot(p.x(), p.y());
        return r > 7.3 && r < 7.7 && p.z() < 4.5;  // the first turn
      },
      [](const Eigen::Vector3d& p) {
        double a = std::atan2(p.y(), p.x());
        if (a < 0) a += 2 * kPi;
        return 7.5 * a;  // arc length along the centre line
      },
      7.5 * 2.2, 7.5 * 6.2);
  EXPECT_NEAR(slope, 4.0 / (2.0 * kPi * 7.5), 0.003);
  // Top deck z = 12 over the core and the half annulus; the core's face is solid (no points inside r < 5.4 below 11.9).
  expectSlab(pts, 0.0, 7.5, 12.0, 11.7, "top deck over the third turn");
  for (const auto& p : pts) {
    if (std::hypot(p.x(), p.y()) < 5.4) {
      ASSERT_GT(p.z(), 11.9) << p.transpose();
    }
    ASSERT_LT(p.z(), 13.05);
  }
  // Outer parapet: 1 m above the ramp at r = 9.5.
  EXPECT_GT(countIn(column(pts, 0.0, -9.5, 0.1), 3.2, 3.9), 0u);
}

TEST(Preprocess, VoxelDownsampleKeepsOneCentroidPerVoxel) {
  // Anchored at the minimum corner (0, 0, 0): voxels of 1 m.
  const Points in = {{0.0, 0.0, 0.0},         {0.5, 0.5, 0.5}, {0.9, 0.1, 0.2},  // voxel (0, 0, 0)
                     {1.5, 0.2, 0.2},         {1.7, 0.4, 0.6},                   // voxel (1, 0, 0)
                     {0.1, 3.2, 0.1},                                            // voxel (0, 3, 0)
                     {std::nan(""), 0.0, 0.0}};
  const Points out = voxelDownsample(in, 1.0);
  ASSERT_EQ(out.size(), 3u);
  std::map<std::tuple<long, long, long>, Eigen::Vector3d> by_voxel;
  for (const auto& p : out)
    by_voxel[{std::lround(std::floor(p.x())), std::lround(std::floor(p.y())), std::lround(std::floor(p.z()))}] = p;
  ASSERT_EQ(by_voxel.size(), 3u);
  EXPECT_TRUE(by_voxel.at({0, 0, 0}).isApprox(Eigen::Vector3d(1.4 / 3, 0.6 / 3, 0.7 / 3), 1e-12));
  EXPECT_TRUE(by_voxel.at({1, 0, 0}).isApprox(Eigen::Vector3d(1.6, 0.3, 0.4), 1e-12));
  EXPECT_TRUE(by_voxel.at({0, 3, 0}).isApprox(Eigen::Vector3d(0.1, 3.2, 0.1), 1e-12));
  EXPECT_TRUE(voxelDownsample({}, 0.2).empty());
  EXPECT_EQ(voxelDownsample(in, 1.0), out);  // deterministic
  for (const double bad : {0.0, -0.1, std::nan(""), HUGE_VAL}) EXPECT_THROW(voxelDownsample(in, bad), ParameterError);
  // On a scene: at most one point per 0.2 m voxel, far fewer points, the same bounds within a voxel.
  const Points& car = scene("car_park").points;
  const Points v = voxelDownsample(car, 0.2);
  EXPECT_LT(v.size(), car.size() / 2);
  Eigen::Vector3d lo = car.front();
  for (const auto& p : car) lo = lo.cwiseMin(p);
  std::set<std::tuple<long, long, long>> voxels;
  for (const auto& p : v) {
    const Eigen::Vector3d q = ((p - lo) / 0.2).array().floor();
    EXPECT_TRUE(voxels.insert({std::lround(q.x()), std::lround(q.y()), std::lround(q.z())}).second) << p.transpose();
  }
}

TEST(Preprocess, QuantizeZRoundsToTheNearestMultiple) {
  const Points in = {{1.0, 2.0, 0.26}, {1.0, 2.0, 0.24}, {0.0, 0.0, -0.26}, {0.0, 0.0, 0.375}, {3.0, 4.0, 1e300}};
  const Points out = quantizeZ(in, 0.25);
  ASSERT_EQ(out.size(), in.size());
  EXPECT_DOUBLE_EQ(out[0].z(), 0.25);
  EXPECT_DOUBLE_EQ(out[1].z(), 0.25);
  EXPECT_DOUBLE_EQ(out[2].z(), -0.25);
  EXPECT_DOUBLE_EQ(out[3].z(), 0.5);  // halves away from zero
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(out[i].head<2>(), in[i].head<2>());
  EXPECT_TRUE(std::isfinite(out[4].z()));
  for (const double bad : {0.0, -1.0, std::nan("")}) EXPECT_THROW(quantizeZ(in, bad), ParameterError);
}

#ifdef SURFEL_NAV_SCENE_TOOL
// ---- surfel_nav_scene --voxel / --quantize-z, run as a user runs it (as in test_tools.cpp) --------------------

namespace fs = std::filesystem;

using test::describe;
using test::readFile;
using test::ToolRun;

fs::path workDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::path(SURFEL_NAV_SCENES_WORK_DIR) / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Runs surfel_nav_scene with `args`; its output goes to `dir`/scene.out and scene.err.
ToolRun runScene(const fs::path& dir, const std::vector<std::string>& args) {
  return test::runTool(SURFEL_NAV_SCENE_TOOL, args, dir / "scene");
}

TEST(SceneTool, VoxelWritesTheDownsampledScene) {
  const fs::path dir = workDir();
  const std::string full = (dir / "full.pcd").string(), coarse = (dir / "v02.pcd").string();
  ASSERT_EQ(runScene(dir, {"--scene", "footbridge", "--out", full}).code, 0);
  const ToolRun r = runScene(dir, {"--scene", "footbridge", "--voxel", "0.2", "--out", coarse});
  ASSERT_EQ(r.code, 0) << describe(r);
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("voxel 0.2 m"), std::string::npos) << r.out;
  const Points written = loadCloud(coarse);
  const Points expected = voxelDownsample(makeScene("footbridge").points, 0.2);
  ASSERT_EQ(written.size(), expected.size());
  EXPECT_NE(r.out.find(std::to_string(expected.size()) + " points"), std::string::npos) << r.out;
  for (std::size_t i = 0; i < written.size(); ++i)
    ASSERT_LT((written[i] - expected[i]).norm(), 1e-4) << i;  // PCD stores float
  EXPECT_LT(written.size(), loadCloud(full).size() / 2);
  // Deterministic.
  const std::string again = (dir / "again.pcd").string();
  ASSERT_EQ(runScene(dir, {"--scene", "footbridge", "--voxel", "0.2", "--out", again}).code, 0);
  EXPECT_EQ(readFile(coarse), readFile(again));
}

TEST(SceneTool, QuantizeZPutsEveryZOnTheGrid) {
  const fs::path dir = workDir();
  const std::string out = (dir / "q.pcd").string();
  const ToolRun r = runScene(dir, {"--scene", "gallery", "--voxel", "0.2", "--quantize-z", "0.05", "--out", out});
  ASSERT_EQ(r.code, 0) << describe(r);
  const Points pts = loadCloud(out);
  ASSERT_FALSE(pts.empty());
  for (const auto& p : pts) ASSERT_NEAR(p.z() / 0.05, std::round(p.z() / 0.05), 1e-3) << p.transpose();
  const ToolRun help = runScene(dir, {"--help"});
  EXPECT_NE(help.out.find("--quantize-z"), std::string::npos);
  EXPECT_NE(help.out.find("--voxel"), std::string::npos);
}

TEST(SceneTool, BadVoxelOrQuantumGivesOneLineAndExitOne) {
  const fs::path dir = workDir();
  const std::string out = (dir / "x.pcd").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--voxel", "0"}, "--voxel"},
      {{"--voxel", "-0.2"}, "--voxel"},
      {{"--voxel", "abc"}, "--voxel"},
      {{"--voxel", "nan"}, "--voxel"},
      {{"--voxel", ""}, "--voxel"},
      {{"--quantize-z", "0"}, "--quantize-z"},
      {{"--quantize-z", "-1"}, "--quantize-z"},
      {{"--quantize-z", "1e999"}, "--quantize-z"},
      {{"--quantize-z", "0.1x"}, "--quantize-z"},
  };
  for (const auto& [extra, expect] : cases) {
    std::vector<std::string> args = {"--scene", "flat", "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    SCOPED_TRACE(extra[0] + " '" + extra[1] + "'");
    const ToolRun r = runScene(dir, args);
    EXPECT_EQ(r.code, 1) << describe(r);
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}
#endif

}  // namespace
