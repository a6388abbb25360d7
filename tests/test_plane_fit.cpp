// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// White-box test of the surfel plane fits (src/map/plane_fit.hpp, compiled in): the least-squares plane's 3x3
// eigenproblem is solved by Newton's method on the characteristic cubic; it must find the plane of a known tilt
// and agree with Eigen's closed-form solver on every kind of neighbourhood.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "map/plane_fit.hpp"

using surfel_nav::detail::fitPlanePca;
using surfel_nav::detail::Neighborhood;
using surfel_nav::detail::Plane;

namespace {

constexpr double kPi = 3.14159265358979323846;

Neighborhood neighborhood(const std::vector<Eigen::Vector3f>& pts) {
  Neighborhood nb;
  nb.reserve(pts.size());
  for (const Eigen::Vector3f& p : pts) {
    nb.x[nb.n] = p.x();
    nb.y[nb.n] = p.y();
    nb.z[nb.n] = p.z();
    ++nb.n;
  }
  return nb;
}

/// The unit normal Eigen's SelfAdjointEigenSolver::computeDirect gives for the points' covariance, in double,
/// and how far it may be off when the moments are summed in float: relative rounding of ~1e-6 of the largest
/// eigenvalue turns the eigenvector by about that over the gap between the two smallest.
Eigen::Vector3d eigenNormal(const std::vector<Eigen::Vector3f>& pts, double* tolerance_rad = nullptr) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : pts) mean += p.cast<double>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : pts) cov += (p.cast<double>() - mean) * (p.cast<double>() - mean).transpose();
  cov /= static_cast<double>(pts.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues();
  if (tolerance_rad) *tolerance_rad = 1e-5 + 1e-5 * ev(2) / (ev(1) - ev(0));
  return eig.eigenvectors().col(0).normalized();
}

double angleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));  // either orientation
}

/// Points of the plane through the origin with the given unit normal: an ellipse of semi-axes a x b in it,
/// Gaussian noise of sigma along the normal.
std::vector<Eigen::Vector3f> patch(const Eigen::Vector3d& normal, double a, double b, double sigma, int n,
                                   std::mt19937& rng) {
  const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<Eigen::Vector3f> pts;
  while (static_cast<int>(pts.size()) < n) {
    const double s = unit(rng), t = unit(rng);
    if (s * s + t * t > 1.0) continue;
    pts.push_back((a * s * u + b * t * v + noise(rng) * normal).cast<float>());
  }
  return pts;
}

Eigen::Vector3d tilted(double tilt_deg, double azimuth_deg) {
  const double t = tilt_deg * kPi / 180.0, z = azimuth_deg * kPi / 180.0;
  return {std::sin(t) * std::cos(z), std::sin(t) * std::sin(z), std::cos(t)};
}

TEST(PlaneFit, FindsTheTiltOfANoiselessPlane) {
  std::mt19937 rng(3);
  for (const double tilt : {0.0, 10.0, 30.0, 45.0, 60.0, 80.0, 89.0, 90.0}) {
    const Eigen::Vector3d n = tilted(tilt, 35.0);
    const Plane plane = fitPlanePca(neighborhood(patch(n, 0.6, 0.6, 0.0, 120, rng)));
    ASSERT_TRUE(plane.ok) << tilt;
    // Float coordinates: the analytic normal to float precision (1e-6 rad = 6e-5 deg).
    EXPECT_LT(angleRad(plane.normal.cast<double>(), n), 1e-5) << tilt;
    EXPECT_GE(plane.normal.z(), 0.f) << tilt;  // oriented up
    EXPECT_NEAR(plane.normal.norm(), 1.f, 1e-6f);
  }
}

TEST(PlaneFit, AgreesWithEigensClosedFormSolverOnEveryKindOfNeighbourhood) {
  // Round, elongated (a strip along a kerb or a rail: 20:1) and nearly isotropic (a bush: the plane is barely
  // defined) patches, thin and noisy, few and many points, at every tilt and heading.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> tilt(0.0, 90.0), azimuth(0.0, 360.0);
  const struct {
    double a, b, sigma;
    int n;
  } kinds[] = {{0.6, 0.6, 0.001, 113}, {0.6, 0.6, 0.02, 113}, {0.6, 0.6, 0.05, 30}, {0.6, 0.03, 0.002, 60},
               {2.7, 2.7, 0.3, 20},    {0.6, 0.5, 0.3, 400},  {0.3, 0.3, 0.0, 8},   {0.6, 0.6, 0.01, 2000}};
  for (const auto& k : kinds)
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d n = tilted(tilt(rng), azimuth(rng));
      const std::vector<Eigen::Vector3f> pts = patch(n, k.a, k.b, k.sigma, k.n, rng);
      const Plane plane = fitPlanePca(neighborhood(pts));
      ASSERT_TRUE(plane.ok);
      // The same eigenvector as Eigen's up to the float moments' rounding.
      double tolerance = 0.0;
      const Eigen::Vector3d expected = eigenNormal(pts, &tolerance);
      EXPECT_LT(angleRad(plane.normal.cast<double>(), expected), tolerance) << k.a << " " << k.b << " " << k.sigma;
      EXPECT_TRUE(plane.normal.allFinite());
      EXPECT_NEAR(plane.normal.norm(), 1.f, 1e-6f);
    }
}

TEST(PlaneFit, RefusesIdenticalAndCollinearPointsAndSolvesIllPosedOnes) {
  std::vector<Eigen::Vector3f> same(20, Eigen::Vector3f(0.1f, -0.2f, 0.3f));
  EXPECT_FALSE(fitPlanePca(neighborhood(same)).ok);
  std::vector<Eigen::Vector3f> line;
  for (int i = 0; i < 30; ++i) line.emplace_back(0.02f * i, 0.01f * i, -0.005f * i);
  EXPECT_FALSE(fitPlanePca(neighborhood(line)).ok);
  // A ring around the x axis (two equal smallest eigenvalues) and the eight corners of a cube (three equal):
  // no well-defined plane, but a finite unit normal, the one Eigen gives.
  std::vector<Eigen::Vector3f> ring;
  for (int i = 0; i < 64; ++i)
    for (const float x : {-0.5f, 0.f, 0.5f})
      ring.emplace_back(x, 0.05f * std::cos(2 * kPi * i / 64), 0.05f * std::sin(2 * kPi * i / 64));
  std::vector<Eigen::Vector3f> cube;
  for (int i = 0; i < 8; ++i) cube.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
  for (const auto* pts : {&ring, &cube}) {
    const Plane plane = fitPlanePca(neighborhood(*pts));
    ASSERT_TRUE(plane.ok);
    EXPECT_TRUE(plane.normal.allFinite());
    EXPECT_NEAR(plane.normal.norm(), 1.f, 1e-6f);
  }
  const Plane ring_plane = fitPlanePca(neighborhood(ring));
  EXPECT_LT(std::abs(ring_plane.normal.x()), 1e-3f);  // the ring's normal is across its axis
}

}  // namespace
