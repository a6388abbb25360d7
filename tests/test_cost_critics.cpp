// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The four critics of paper eqs. 2-5 against analytic terrain, and the cost of eq. 6.
#include <gtest/gtest.h>

#include "surfel_nav/map/cost_critics.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

using test::deg;
using test::rad;

TEST(CostCritics, FlatPlaneHasZeroTiltRoughnessClearance) {
  const SurfelMap map = SurfelMap::build(test::flatPlane());
  const Surfel& s = test::surfelAt(map, 0.3, -0.7, 0.0);
  EXPECT_NEAR(s.tilt_deg, 0.0, 1e-3);
  EXPECT_NEAR(s.roughness_m, 0.0, 1e-5);
  EXPECT_NEAR(s.clearance_m, 0.0, 1e-5);
  EXPECT_NEAR(s.height_diff_m, 0.0, 1e-5);
  EXPECT_TRUE(s.traversable());
  EXPECT_NEAR(s.cost, 0.0, 1e-3);
  EXPECT_NEAR(s.normal.z(), 1.0, 1e-6);
}

struct Slope {
  double angle_deg;
  double azimuth_deg;  // direction of steepest ascent
};

class TiltMatchesInclinedPlane : public ::testing::TestWithParam<Slope> {};

TEST_P(TiltMatchesInclinedPlane, WithinHalfADegree) {
  const Slope sl = GetParam();
  const double g = std::tan(rad(sl.angle_deg));
  const double gx = g * std::cos(rad(sl.azimuth_deg)), gy = g * std::sin(rad(sl.azimuth_deg));
  const auto f = [&](double x, double y) { return gx * x + gy * y; };
  const SurfelMap map = SurfelMap::build(test::heightField(-4, 4, -4, 4, 0.05, f, 0.005));
  // Eq. 2: t = max(|atan2(n_x, n_z)|, |atan2(n_y, n_z)|) with n ~ (-gx, -gy, 1).
  const double expected = std::max(deg(std::atan(std::abs(gx))), deg(std::atan(std::abs(gy))));
  const Surfel& s = test::surfelAt(map, 0.4, 0.2, f(0.4, 0.2));
  EXPECT_NEAR(s.tilt_deg, expected, 0.5);
  const double limit = map.params().critics.tilt_deg.max;
  if (std::abs(expected - limit) > 0.5) {  // at the limit itself either answer is right
    EXPECT_EQ((s.failed & kTiltFailed) != 0, expected > limit);
    if (expected < limit) {
      EXPECT_TRUE(s.traversable()) << CostCritics::describe(s.failed);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Slopes, TiltMatchesInclinedPlane,
                         ::testing::Values(Slope{5, 0}, Slope{20, 90}, Slope{35, 0}, Slope{20, 45}, Slope{12, 210}));

// Eq. 2 straight from a normal: the larger of roll and pitch. A wall is 90 degrees whichever sign its zero n_z
// carries (atan2(-0, -0) is -180 degrees: a plane fit's -0 once made walls 180 degrees).
TEST(CostCritics, TiltIsTheLargerOfRollAndPitch) {
  const auto tilt = [](float x, float y, float z) { return CostCritics::tiltDeg(Eigen::Vector3f(x, y, z)); };
  const auto atan2Deg = [](float a, float b) { return deg(std::atan2(static_cast<double>(a), static_cast<double>(b))); };
  EXPECT_DOUBLE_EQ(tilt(0.f, 0.f, 1.f), 0.0);
  EXPECT_NEAR(tilt(-0.5f, 0.2f, 0.8f), atan2Deg(0.5f, 0.8f), 1e-9);  // roll the larger
  EXPECT_NEAR(tilt(0.1f, -0.6f, 0.7f), atan2Deg(0.6f, 0.7f), 1e-9);  // pitch the larger
  EXPECT_NEAR(tilt(0.3f, 0.3f, 0.5f), atan2Deg(0.3f, 0.5f), 1e-9);   // both the same
  for (const float zero : {0.f, -0.f})
    for (const Eigen::Vector3f& wall : {Eigen::Vector3f(1.f, 0.f, zero), Eigen::Vector3f(-0.f, 1.f, zero),
                                        Eigen::Vector3f(0.f, -1.f, zero), Eigen::Vector3f(0.6f, -0.8f, zero)})
      EXPECT_DOUBLE_EQ(CostCritics::tiltDeg(wall), 90.0) << wall.transpose() << " n_z " << zero;
}

TEST(CostCritics, RoughnessMatchesGaussianNoise) {
  for (const double sigma : {0.01, 0.03}) {
    const SurfelMap map = SurfelMap::build(test::flatPlane(4.0, 0.03, sigma));
    double sum = 0.0;
    int n = 0;
    for (double x = -2; x <= 2; x += 0.5)
      for (double y = -2; y <= 2; y += 0.5) {
        sum += test::surfelAt(map, x, y, 0.0).roughness_m;
        ++n;
      }
    // Mean |N(0, sigma)| = sigma * sqrt(2 / pi).
    EXPECT_NEAR(sum / n, sigma * std::sqrt(2.0 / test::kPi), 0.2 * sigma * std::sqrt(2.0 / test::kPi)) << sigma;
  }
}

TEST(CostCritics, HeightDiffEqualsStepHeight) {
  const double h = 0.12;
  const auto f = [&](double x, double) { return x >= 0.0 ? h : 0.0; };
  const SurfelMap map = SurfelMap::build(test::heightField(-4, 4, -4, 4, 0.05, f));
  const Surfel& s = test::surfelAt(map, 0.2, 0.0, h);
  EXPECT_NEAR(s.height_diff_m, h, 1e-4);
  // Far from the step the ground is flat again.
  EXPECT_NEAR(test::surfelAt(map, 2.5, 0.0, h).height_diff_m, 0.0, 1e-4);
}

TEST(CostCritics, ClearanceMeasuresRockHeight) {
  const auto withRock = [](double h) {
    // A rock of radius 0.12 m and height h (flat top) on flat ground, at (0, 0).
    auto pts = test::flatPlane(3.0, 0.04);
    for (auto& p : pts)
      if (p.head<2>().norm() <= 0.12) p.z() = h;
    return SurfelMap::build(pts);
  };
  for (const double h : {0.1, 0.3}) {
    const SurfelMap map = withRock(h);
    // The surfel beside the rock sees ground (the RANSAC plane) and the rock above it.
    const Surfel& s = test::surfelAt(map, 0.3, 0.0, 0.0);
    EXPECT_NEAR(s.clearance_m, h, 0.01) << h;
    const bool too_high = h > map.params().critics.clearance_m.max;
    EXPECT_EQ((s.failed & kClearanceFailed) != 0, too_high) << h;
    EXPECT_EQ(s.traversable(), !too_high) << h;
  }
}

TEST(CostCritics, CostIsWeightedNormalisedSumScaledToM) {
  CriticParams p;
  const CostCritics critics(p);
  CriticValues v;
  v.tilt_deg = 10.0;      // 0.5 of [0, 20]
  v.roughness_m = 0.04;   // 0.5 of [0, 0.08]
  v.height_diff_m = 0.0;  // 0
  v.clearance_m = 0.2;    // 1.0 of [0, 0.2]
  EXPECT_NEAR(critics.cost(v), 255.0 * (0.25 * 0.5 + 0.25 * 0.5 + 0.25 * 1.0), 1e-9);
  EXPECT_EQ(critics.failedCritics(v), 0);
  v.clearance_m = 0.21;
  EXPECT_EQ(critics.failedCritics(v), kClearanceFailed);
  EXPECT_DOUBLE_EQ(critics.cost(v), 255.0);
  p.w_tilt = 1.0;
  p.w_roughness = p.w_height_diff = p.w_clearance = 0.0;
  v.clearance_m = 0.0;
  EXPECT_NEAR(CostCritics(p).cost(v), 127.5, 1e-9);
  EXPECT_EQ(CostCritics::describe(kTiltFailed | kClearanceFailed), "tilt, ground clearance");
}

TEST(CostCritics, PcaFitAgreesWithRansacOnCleanPlanes) {
  SurfelMapParams params;
  params.plane_fit = PlaneFit::Pca;
  const auto f = [](double x, double) { return std::tan(rad(15.0)) * x; };
  const SurfelMap map = SurfelMap::build(test::heightField(-3, 3, -3, 3, 0.05, f, 0.005), params);
  EXPECT_NEAR(test::surfelAt(map, 0.0, 0.0, 0.0).tilt_deg, 15.0, 0.5);
}

}  // namespace
}  // namespace surfel_nav
