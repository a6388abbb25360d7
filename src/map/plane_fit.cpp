// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/plane_fit.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace surfel_nav::detail {
namespace {

/// splitmix64: a tiny, well-mixed generator; enough for picking RANSAC triples.
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

}  // namespace

void orientUp(Plane& plane) {
  const Eigen::Vector3f& n = plane.normal;
  const bool flip = n.z() < 0.f || (n.z() == 0.f && (n.x() < 0.f || (n.x() == 0.f && n.y() < 0.f)));
  if (flip) {
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
}

Plane fitPlanePca(const Eigen::Vector3f* pts, std::size_t n, const std::uint8_t* use) {
  Plane plane;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!use || use[i]) {
      mean += pts[i].cast<double>();
      ++m;
    }
  if (m < 3) return plane;
  mean /= static_cast<double>(m);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i)
    if (!use || use[i]) {
      const Eigen::Vector3d q = pts[i].cast<double>() - mean;
      cov.noalias() += q * q.transpose();
    }
  cov /= static_cast<double>(m);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
  // Degenerate: identical or collinear points give no plane (second eigenvalue vanishes).
  if (!(ev(2) > 0.0) || ev(1) <= 1e-10 * ev(2) || ev(1) < 1e-14) return plane;
  Eigen::Vector3d normal = eig.eigenvectors().col(0).normalized();
  if (!normal.allFinite()) return plane;
  plane.ok = true;
  plane.normal = normal.cast<float>();
  plane.d = static_cast<float>(-normal.dot(mean));
  orientUp(plane);
  return plane;
}

Plane fitPlaneRansac(const Eigen::Vector3f* pts, std::size_t n, const SurfelMapParams& params, std::uint64_t seed,
                     std::vector<std::uint8_t>& scratch) {
  if (n < 3) return {};
  SplitMix64 rng{seed * 0x2545F4914F6CDD1Dull + 1};
  const float thr = static_cast<float>(params.ransac_threshold_m);
  const double log_fail = std::log(1.0 - params.ransac_confidence);
  std::size_t best_inliers = 0;
  Eigen::Vector3f best_n = Eigen::Vector3f::UnitZ();
  float best_d = 0.f;
  std::size_t needed = static_cast<std::size_t>(params.ransac_max_iterations);
  for (std::size_t it = 0; it < needed && it < static_cast<std::size_t>(params.ransac_max_iterations); ++it) {
    const std::size_t a = rng.below(n), b = rng.below(n), c = rng.below(n);
    if (a == b || b == c || a == c) continue;
    Eigen::Vector3f nrm = (pts[b] - pts[a]).cross(pts[c] - pts[a]);
    const float len = nrm.norm();
    if (!(len > 1e-9f)) continue;
    nrm /= len;
    const float d = -nrm.dot(pts[a]);
    std::size_t inl = 0;
    for (std::size_t i = 0; i < n; ++i) inl += std::abs(nrm.dot(pts[i]) + d) <= thr;
    if (inl > best_inliers) {
      best_inliers = inl;
      best_n = nrm;
      best_d = d;
      // Adaptive stop: iterations that find an all-inlier triple with the requested confidence.
      const double w = static_cast<double>(inl) / static_cast<double>(n);
      const double p_good = w * w * w;
      if (p_good >= 1.0 - 1e-12) {
        needed = it + 1;
      } else {
        const double k = log_fail / std::log(1.0 - p_good);
        if (std::isfinite(k)) needed = std::min<std::size_t>(needed, static_cast<std::size_t>(std::ceil(k)));
      }
    }
  }
  if (best_inliers < 3) return fitPlanePca(pts, n);
  scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch[i] = std::abs(best_n.dot(pts[i]) + best_d) <= thr;
  Plane refined = fitPlanePca(pts, n, scratch.data());
  if (!refined.ok) {  // inliers degenerate (e.g. collinear): keep the RANSAC hypothesis
    refined.ok = true;
    refined.normal = best_n;
    refined.d = best_d;
    orientUp(refined);
  }
  return refined;
}

}  // namespace surfel_nav::detail
