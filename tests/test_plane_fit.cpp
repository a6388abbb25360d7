// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// White-box test of the surfel plane fits (src/map/plane_fit.hpp, compiled in): the least-squares plane's 3x3
// eigenproblem is solved by Newton's method on the characteristic cubic; it must find the plane of a known tilt
// and agree with Eigen's closed-form solver on every kind of neighbourhood.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "map/plane_fit.hpp"

using surfel_nav::detail::fitPlanePca;
using surfel_nav::detail::fitPlaneRansac;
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

/// MSAC's cost of a plane over points as fitPlaneRansac defines it, every point costed: the distance scaled by
/// sqrt(1024) / thr, its square truncated at 1024 and rounded down; and the inliers, the points costing < 1024.
std::pair<std::uint64_t, std::size_t> msacCost(const float* x, const float* y, const float* z, std::size_t n,
                                               const Eigen::Vector3f& nrm, float d, float thr) {
  const float k = std::sqrt(1024.f) / thr;
  const float ax = nrm.x() * k, ay = nrm.y() * k, az = nrm.z() * k, ad = d * k;
  std::uint64_t cost = 0;
  std::size_t inliers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float r = ax * x[i] + ay * y[i] + az * z[i] + ad, c = r * r;
    cost += c < 1024.f ? static_cast<std::uint64_t>(c) : 1024u;
    inliers += c < 1024.f;
  }
  return {cost, inliers};
}

/// fitPlaneRansac written plainly: one hypothesis at a time with Eigen's cross(), norm() and dot(), every point
/// costed (no bail-out); on more than 128 points the hypotheses are costed on the points floor(j n / 128),
/// the 4 lowest (ties: the earlier) then on all points, the lowest (ties: the first of the 4) winning; the
/// adaptive stop from the inliers of the best so far on the costed points. The same generator and refinement.
Plane ransacOneAtATime(const Neighborhood& nb, const surfel_nav::SurfelMapParams& params, std::uint64_t seed) {
  const std::size_t n = nb.size();
  const float *x = nb.x.data(), *y = nb.y.data(), *z = nb.z.data();
  std::vector<float> sx, sy, sz;
  const std::size_t m = std::min<std::size_t>(n, 128);
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = n > 128 ? j * n / 128 : j;
    sx.push_back(x[i]);
    sy.push_back(y[i]);
    sz.push_back(z[i]);
  }
  std::uint64_t s = seed * 0x2545F4914F6CDD1Dull + 1;
  const auto below = [&s](std::size_t k) {  // splitmix64
    std::uint64_t v = (s += 0x9E3779B97F4A7C15ull);
    v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ull;
    v = (v ^ (v >> 27)) * 0x94D049BB133111EBull;
    return static_cast<std::size_t>((v ^ (v >> 31)) % k);
  };
  const float thr = static_cast<float>(params.ransac_threshold_m);
  const double log_fail = std::log(1.0 - params.ransac_confidence);
  std::size_t needed = static_cast<std::size_t>(params.ransac_max_iterations);
  struct Hypothesis {
    std::uint64_t cost;
    std::size_t order;
    Eigen::Vector3f n;
    float d;
  };
  std::vector<Hypothesis> all;
  for (std::size_t it = 0; it < needed; ++it) {
    const std::size_t a = below(n), b = below(n), c = below(n);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3f pa(x[a], y[a], z[a]);
    Eigen::Vector3f nrm = (Eigen::Vector3f(x[b], y[b], z[b]) - pa).cross(Eigen::Vector3f(x[c], y[c], z[c]) - pa);
    const float len = nrm.norm();
    if (!(len > 1e-9f)) continue;
    nrm /= len;
    const float d = -nrm.dot(pa);
    const auto [cost, inl] = msacCost(sx.data(), sy.data(), sz.data(), m, nrm, d, thr);
    const bool best_so_far = std::all_of(all.begin(), all.end(), [&](const Hypothesis& h) { return cost < h.cost; });
    all.push_back({cost, it, nrm, d});
    if (!best_so_far) continue;
    const double w = static_cast<double>(inl) / static_cast<double>(m), p_good = w * w * w;
    if (p_good >= 1.0 - 1e-12) {
      needed = it + 1;
    } else {
      const double k = log_fail / std::log(1.0 - p_good);
      if (std::isfinite(k)) needed = std::min<std::size_t>(needed, static_cast<std::size_t>(std::ceil(k)));
    }
  }
  if (all.empty()) return fitPlanePca(nb);
  std::sort(all.begin(), all.end(), [](const Hypothesis& a, const Hypothesis& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.order < b.order;
  });
  Hypothesis best = all.front();
  if (n > 128) {
    std::uint64_t best_cost = std::numeric_limits<std::uint64_t>::max();
    for (std::size_t k = 0; k < std::min<std::size_t>(4, all.size()); ++k) {
      const std::uint64_t cost = msacCost(x, y, z, n, all[k].n, all[k].d, thr).first;
      if (cost < best_cost) {
        best_cost = cost;
        best = all[k];
      }
    }
  }
  std::vector<float> use(n);
  for (std::size_t i = 0; i < n; ++i)
    use[i] = std::abs(best.n.x() * x[i] + best.n.y() * y[i] + best.n.z() * z[i] + best.d) <= thr ? 1.f : 0.f;
  Plane refined = fitPlanePca(nb, use.data());
  if (!refined.ok) {
    refined.ok = true;
    refined.normal = best.n;
    refined.d = best.d;
    surfel_nav::detail::orientUp(refined);
  }
  return refined;
}

TEST(PlaneFit, RansacInBatchesFindsTheSamePlaneBitForBitAsOneHypothesisAtATime) {
  // Neighbourhoods that take RANSAC from one iteration to its cap: a clean plane at tilts up to 60 deg, ground
  // on a 0.1 m grid, either with a thin slab's other face, a wall or clutter added, and few points (repeated
  // draws) or many (costed on a subset).
  surfel_nav::SurfelMapParams params;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<float> scratch;
  int mostly_outliers = 0, on_a_subset = 0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d n = tilted(60.0 * (k % 7) / 6.0, 37.0 * k);
    const int count = 4 + static_cast<int>(rng() % (k % 3 == 0 ? 400 : 90));
    std::vector<Eigen::Vector3f> pts = patch(n, 0.6, 0.6, 0.02 * (k % 3), count, rng);
    if (k % 2 == 0) {  // ground on a 0.1 m grid (a gridded or voxelised cloud), seen from a surfel 0.6 m round
      pts.clear();
      std::normal_distribution<double> noise(0.0, 0.02);
      const double ox = 0.1 * unit(rng), oy = 0.1 * unit(rng);
      for (int i = -6; i <= 6; ++i)
        for (int j = -6; j <= 6; ++j) {
          const double px = 0.1 * i + ox, py = 0.1 * j + oy;
          if (px * px + py * py > 0.36) continue;
          pts.emplace_back(static_cast<float>(px), static_cast<float>(py),
                           static_cast<float>(0.2 * px - 0.1 * py + 0.05 * std::sin(7.0 * px) + noise(rng)));
        }
    }
    const int outliers = static_cast<int>(rng() % (count + 1)) * (k % 4) / 4;
    for (int i = 0; i < outliers; ++i) {
      if (k % 5 == 0)  // the face beneath, 0.25 m down
        pts.push_back((pts[static_cast<std::size_t>(i) % pts.size()].cast<double>() - 0.25 * n).cast<float>());
      else if (k % 5 == 1)  // a wall
        pts.push_back(Eigen::Vector3f(0.3f, static_cast<float>(0.6 * unit(rng)), static_cast<float>(0.6 * unit(rng))));
      else
        pts.push_back(Eigen::Vector3d(0.6 * unit(rng), 0.6 * unit(rng), 0.6 * unit(rng)).cast<float>());
    }
    Neighborhood nb = neighborhood(pts);
    const Plane got = fitPlaneRansac(nb, params, static_cast<std::uint64_t>(k), scratch);
    const Plane want = ransacOneAtATime(nb, params, static_cast<std::uint64_t>(k));
    ASSERT_EQ(got.ok, want.ok) << k;
    ASSERT_EQ(got.normal, want.normal) << k << ": " << got.normal.transpose() << " vs " << want.normal.transpose();
    ASSERT_EQ(got.d, want.d) << k;
    mostly_outliers += outliers > count / 2;
    on_a_subset += nb.size() > 128;
  }
  EXPECT_GT(mostly_outliers, 100);
  EXPECT_GT(on_a_subset, 500);
}

TEST(PlaneFit, RansacHypothesesAreEigensCrossNormAndDotBitForBit) {
  // planeThrough (the batched RANSAC's per-lane arithmetic) against Eigen's cross(), norm() and dot(), whose
  // sums of three terms pair the last two first: random triples, triples of a 0.1 m grid (gridded clouds) and
  // nearly collinear ones.
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> unit(-0.6f, 0.6f);
  int compared = 0;
  for (int k = 0; k < 300000; ++k) {
    Eigen::Vector3f p[3];
    for (Eigen::Vector3f& q : p) {
      q = Eigen::Vector3f(unit(rng), unit(rng), 0.2f * unit(rng));
      if (k % 3 == 1) q.head<2>() = (q.head<2>() * 10.f).array().round().matrix() * 0.1f;
    }
    if (k % 3 == 2) p[2] = p[0] + 0.5f * (p[1] - p[0]) + Eigen::Vector3f(1e-4f * unit(rng), 0.f, 0.f);
    Eigen::Vector3f n = (p[1] - p[0]).cross(p[2] - p[0]);
    const float len = n.norm();
    if (!(len > 1e-9f)) continue;
    n /= len;
    const float d = -n.dot(p[0]);
    float nx, ny, nz, dd;
    ASSERT_EQ(surfel_nav::detail::planeThrough(p[0], p[1], p[2], nx, ny, nz, dd), len) << k;
    ASSERT_EQ(Eigen::Vector3f(nx, ny, nz), n) << k;
    ASSERT_EQ(dd, d) << k;
    ++compared;
  }
  EXPECT_GT(compared, 290000);
}

}  // namespace
