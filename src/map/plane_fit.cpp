// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/plane_fit.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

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

/// Points per block of planeCost: after each, a plane that can no longer beat the best stops counting.
constexpr std::size_t kCostBlock = 64;
/// Points a hypothesis is costed on in a neighbourhood larger than this (RANSAC on a subset)...
constexpr std::size_t kScoredPoints = 128;
/// ... and the hypotheses best on them that are then costed on all the points.
constexpr std::size_t kVerified = 4;
/// Points a vector of planeCost holds (AVX2: 8 floats).
constexpr std::size_t kCostLanes = 8;
/// A point's cost in planeCost is min(r^2 / thr^2, 1) in units of 1 / kCostScale, rounded down.
constexpr float kCostScale = 1024.f;

/// MSAC's truncated quadratic cost of the plane n.p + d = 0 over the points (Torr and Zisserman 2000): each
/// point costs (r / thr)^2 of its distance r, at most 1 (an outlier; so does a NaN point). Summed block by
/// block; once it reaches `best`, it returns what it has (>= best: the caller keeps its best plane either way);
/// otherwise it also sets `inliers`, the points costing less than 1. The costs are integers (1/1024 steps), so
/// the same plane wins in any order and at any vector width, and the AVX2 copy (chosen at run time where the
/// CPU has it; no FMA, the same rounding) changes no map. Inlier counting would prefer a plane tilted across a
/// step, whose band holds both levels' points, to the level the surfel stands on.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
__attribute__((target_clones("avx2", "default")))
#endif
std::uint64_t
planeCost(const float* x, const float* y, const float* z, std::size_t n, float nx, float ny, float nz, float d,
          float thr, std::uint64_t best, std::uint32_t& inliers) {
  // The plane scaled so that its distance is r * sqrt(kCostScale) / thr: the cost is its square.
  const float k = std::sqrt(kCostScale) / thr;
  const float ax = nx * k, ay = ny * k, az = nz * k, ad = d * k;
  std::uint64_t cost = 0;
  std::uint32_t inl = 0;
  for (std::size_t b = 0; b < n; b += kCostBlock) {
    const std::size_t e = std::min(n, b + kCostBlock);
    std::int32_t block = 0, block_inl = 0;  // int32: AVX2 converts floats only to signed integers
#pragma omp simd reduction(+ : block, block_inl)
    for (std::size_t i = b; i < e; ++i) {
      const float r = ax * x[i] + ay * y[i] + az * z[i] + ad;
      const float c = r * r;
      block += static_cast<std::int32_t>(c < kCostScale ? c : kCostScale);
      block_inl += c < kCostScale;
    }
    cost += static_cast<std::uint32_t>(block);
    inl += static_cast<std::uint32_t>(block_inl);
    if (cost >= best) return cost;
  }
  inliers = inl;
  return cost;
}

/// The eigenvalues (ascending) of the symmetric 3x3 `cov` and the unit eigenvector of the smallest, as
/// Eigen's SelfAdjointEigenSolver::computeDirect finds them (the matrix shifted by its mean eigenvalue and
/// scaled into [-1, 1], the eigenvector as the kernel of (B - l0 I) by Eigen's cross products), but with the
/// smallest root of the characteristic cubic found by Newton's method instead of its trigonometric solution:
/// no atan2 / cos / sin, half the solver's instructions (callgrind: ~330 against ~690 a fit). false when l0 is
/// not well apart from l1 (a line or a sphere of points, where the kernel is ill-posed): the caller then asks
/// Eigen.
bool smallestEigenvector(const Eigen::Matrix3d& cov, Eigen::Vector3d& ev, Eigen::Vector3d& normal) {
  const double shift = cov.trace() / 3.0;
  Eigen::Matrix3d b = cov;
  b.diagonal().array() -= shift;
  const double scale = b.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return false;
  b /= scale;
  // B is traceless: det(B - x I) = 0 is the depressed cubic x^3 - p x - q = 0, p = tr(B^2) / 2, q = det(B),
  // whose three real roots lie in [-2 sqrt(p/3), 2 sqrt(p/3)]. From that lower bound f = x^3 - p x - q is
  // negative, increasing and concave up to the smallest root, so Newton's steps rise to it without passing it.
  const double p = 0.5 * (b(0, 0) * b(0, 0) + b(1, 1) * b(1, 1) + b(2, 2) * b(2, 2)) + b(0, 1) * b(0, 1) +
                   b(0, 2) * b(0, 2) + b(1, 2) * b(1, 2);
  const double q = b.determinant();
  double x = -2.0 * std::sqrt(p / 3.0);
  for (int it = 0; it < 64; ++it) {
    const double f = (x * x - p) * x - q, df = 3.0 * x * x - p;
    if (!(f < 0.0) || !(df > 0.0)) break;
    const double next = x - f / df;
    if (!(next > x)) break;
    x = next;
  }
  // The other two roots from the quadratic left once (x - l0) is divided out.
  const double r = std::sqrt(std::max(0.0, 4.0 * p - 3.0 * x * x));
  const double l1 = 0.5 * (-x - r), l2 = 0.5 * (-x + r);
  if (!(l1 - x > 1e-6 * (l2 - x))) return false;
  Eigen::Matrix3d k = b;
  k.diagonal().array() -= x;
  Eigen::Index i0;
  k.diagonal().cwiseAbs().maxCoeff(&i0);
  const Eigen::Vector3d rep = k.col(i0);
  const Eigen::Vector3d c0 = rep.cross(k.col((i0 + 1) % 3)), c1 = rep.cross(k.col((i0 + 2) % 3));
  const double n0 = c0.squaredNorm(), n1 = c1.squaredNorm();
  normal = n0 > n1 ? Eigen::Vector3d(c0 / std::sqrt(n0)) : Eigen::Vector3d(c1 / std::sqrt(n1));
  ev = Eigen::Vector3d(x, l1, l2) * scale + Eigen::Vector3d::Constant(shift);
  return true;
}

}  // namespace

void orientUp(Plane& plane) {
  const Eigen::Vector3f& n = plane.normal;
  const bool flip = n.z() < 0.f || (n.z() == 0.f && (n.x() < 0.f || (n.x() == 0.f && n.y() < 0.f)));
  if (flip) {
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
}

Plane fitPlanePca(const Neighborhood& nb, const float* use) {
  Plane plane;
  const std::size_t n = nb.size();
  const float *x = nb.x.data(), *y = nb.y.data(), *z = nb.z.data();
  // One pass of moments in float (surfel-local coordinates are within r_s), solved in double. The sums are
  // vectorised (a fixed lane order: the same result on every run of the same binary, any thread count).
  float w = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  const auto accumulate = [&](const auto weight) {
#pragma omp simd reduction(+ : w, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz)
    for (std::size_t i = 0; i < n; ++i) {
      const float u = weight(i);
      const float ux = u * x[i], uy = u * y[i], uz = u * z[i];
      w += u;
      sx += ux;
      sy += uy;
      sz += uz;
      sxx += ux * x[i];
      sxy += ux * y[i];
      sxz += ux * z[i];
      syy += uy * y[i];
      syz += uy * z[i];
      szz += uz * z[i];
    }
  };
  if (use)
    accumulate([use](std::size_t i) { return use[i]; });
  else
    accumulate([](std::size_t) { return 1.f; });
  if (w < 3.f) return plane;
  const double m = w;
  const Eigen::Vector3d mean(sx / m, sy / m, sz / m);
  Eigen::Matrix3d cov;
  cov << sxx / m, sxy / m, sxz / m, sxy / m, syy / m, syz / m, sxz / m, syz / m, szz / m;
  cov -= mean * mean.transpose();
  Eigen::Vector3d ev, normal;  // eigenvalues ascending; eigenvector of the smallest
  if (!smallestEigenvector(cov, ev, normal)) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    ev = eig.eigenvalues();
    normal = eig.eigenvectors().col(0);
  }
  // Degenerate: identical or collinear points give no plane (second eigenvalue vanishes). The float moments
  // leave rounding of ~1e-7 of the points' mean square distance from the frame's origin (the surfel centre)
  // in the covariance: a second eigenvalue below 1e-5 of it is that rounding (e.g. duplicates of one point).
  const double rounding = 1e-5 * (sxx + syy + szz) / m;
  if (!(ev(2) > 0.0) || ev(1) <= 1e-10 * ev(2) || ev(1) < 1e-12 || ev(1) <= rounding) return plane;
  normal.normalize();
  if (!normal.allFinite()) return plane;
  plane.ok = true;
  plane.normal = normal.cast<float>();
  plane.d = static_cast<float>(-normal.dot(mean));
  orientUp(plane);
  return plane;
}

namespace {
/// log(1 - confidence) of the adaptive stop, once per confidence on each thread instead of once per fit.
double logFailure(double confidence) {
  thread_local double last_confidence = std::numeric_limits<double>::quiet_NaN(), last_log = 0.0;
  if (!(confidence == last_confidence)) {
    last_log = std::log(1.0 - confidence);
    last_confidence = confidence;
  }
  return last_log;
}
}  // namespace

Plane fitPlaneRansac(Neighborhood& nb, const SurfelMapParams& params, std::uint64_t seed, std::vector<float>& scratch) {
  const std::size_t n = nb.size();
  if (n < 3) return {};
  // Costed in whole vectors: the NaN points after the last cost every plane the same (an outlier each).
  const std::size_t padded = nb.padWithNaN(kCostLanes);
  const float *x = nb.x.data(), *y = nb.y.data(), *z = nb.z.data();
  SplitMix64 rng{seed * 0x2545F4914F6CDD1Dull + 1};
  const float thr = static_cast<float>(params.ransac_threshold_m);
  const double log_fail = logFailure(params.ransac_confidence);
  // A large neighbourhood (walls, trees, a dense scan's near field) scores its hypotheses on kScoredPoints of
  // its points, spread evenly over it; the kVerified best are then costed on all points, the lowest winning.
  // A small one scores on all its points and keeps its best: nothing to verify.
  const bool subset = n > kScoredPoints;
  const std::size_t m = subset ? kScoredPoints : padded, keep = subset ? kVerified : 1;
  float px[kScoredPoints], py[kScoredPoints], pz[kScoredPoints];
  const float *sx = x, *sy = y, *sz = z;
  if (subset) {
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = j * n / kScoredPoints;  // a shift, not a division
      px[j] = x[i];
      py[j] = y[i];
      pz[j] = z[i];
    }
    sx = px;
    sy = py;
    sz = pz;
  }
  // The hypotheses kept, by their cost on the scored points (ascending; a tie keeps the earlier first).
  struct Kept {
    std::uint64_t cost;
    float nx, ny, nz, d;
  };
  Kept kept[kVerified];
  std::size_t num_kept = 0;
  std::size_t best_inliers = 0;
  const std::size_t max_it = static_cast<std::size_t>(params.ransac_max_iterations);
  std::size_t needed = max_it;
  // Hypotheses up to kBatch at a time: their triples drawn in the same order, their planes computed side by
  // side (each with the same arithmetic as alone: the same planes), then costed one after the other. A plane's
  // chain (cross product, square root, division) is long and the costing short, so one at a time the core
  // mostly waits on it. The draws past the last iteration are not used. The first hypothesis goes alone: on a
  // clean surface it is all inliers and needs one or two more, which a batch of four would draw (each draw a
  // 64-bit division) and compute in vain.
  constexpr std::size_t kBatch = 4;
  for (std::size_t it = 0, batch = 1; it < needed; it += batch, batch = std::min(kBatch, needed - it)) {
    float hx[kBatch], hy[kBatch], hz[kBatch], hd[kBatch];
    bool usable[kBatch];
    for (std::size_t k = 0; k < batch; ++k) {
      const std::size_t a = rng.below(n), b = rng.below(n), c = rng.below(n);
      const Eigen::Vector3f pa(x[a], y[a], z[a]);
      const float len = planeThrough(pa, {x[b], y[b], z[b]}, {x[c], y[c], z[c]}, hx[k], hy[k], hz[k], hd[k]);
      usable[k] = !(a == b || b == c || a == c) && len > 1e-9f;
    }
    for (std::size_t k = 0; k < batch && it + k < needed; ++k) {
      if (!usable[k]) continue;
      const std::uint64_t bar = num_kept == keep ? kept[keep - 1].cost : std::numeric_limits<std::uint64_t>::max();
      std::uint32_t inl = 0;
      const std::uint64_t cost = planeCost(sx, sy, sz, m, hx[k], hy[k], hz[k], hd[k], thr, bar, inl);
      if (cost >= bar) continue;
      std::size_t at = std::min(num_kept, keep - 1);
      for (; at > 0 && kept[at - 1].cost > cost; --at) kept[at] = kept[at - 1];
      kept[at] = {cost, hx[k], hy[k], hz[k], hd[k]};
      num_kept = std::min(num_kept + 1, keep);
      if (at > 0) continue;
      best_inliers = inl;
      // Adaptive stop: iterations that find an all-inlier triple with the requested confidence.
      const double w = static_cast<double>(inl) / static_cast<double>(subset ? m : n);
      const double p_good = w * w * w;
      if (p_good >= 1.0 - 1e-12) {
        needed = it + k + 1;
      } else {
        const double q = log_fail / std::log(1.0 - p_good);
        if (std::isfinite(q)) needed = std::min<std::size_t>(needed, static_cast<std::size_t>(std::ceil(q)));
      }
    }
  }
  if (num_kept == 0) return fitPlanePca(nb);
  std::size_t best = 0;
  if (subset) {
    std::uint64_t best_cost = std::numeric_limits<std::uint64_t>::max();
    for (std::size_t k = 0; k < num_kept; ++k) {
      std::uint32_t inl = 0;
      const std::uint64_t cost =
          planeCost(x, y, z, padded, kept[k].nx, kept[k].ny, kept[k].nz, kept[k].d, thr, best_cost, inl);
      if (cost >= best_cost) continue;
      best_cost = cost;
      best = k;
      best_inliers = inl;
    }
  }
  const Eigen::Vector3f best_n(kept[best].nx, kept[best].ny, kept[best].nz);
  const float best_d = kept[best].d;
  if (best_inliers < 3) return fitPlanePca(nb);
  scratch.resize(n);
  const float nx = best_n.x(), ny = best_n.y(), nz = best_n.z();
  for (std::size_t i = 0; i < n; ++i)
    scratch[i] = std::abs(nx * x[i] + ny * y[i] + nz * z[i] + best_d) <= thr ? 1.f : 0.f;
  Plane refined = fitPlanePca(nb, scratch.data());
  if (!refined.ok) {  // inliers degenerate (e.g. collinear): keep the RANSAC hypothesis
    refined.ok = true;
    refined.normal = best_n;
    refined.d = best_d;
    orientUp(refined);
  }
  return refined;
}

}  // namespace surfel_nav::detail
