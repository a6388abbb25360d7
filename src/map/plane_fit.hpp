// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "surfel_nav/map/surfel_map_params.hpp"

namespace surfel_nav::detail {

/// Plane n.x + d = 0 with unit n oriented n_z >= 0 (the orientation rule: normals point up; an exactly
/// vertical plane points towards +x, then +y).
struct Plane {
  bool ok = false;  ///< false when the points are too few or degenerate (collinear / identical).
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0.f;
};

/// The neighbourhood of one surfel, surfel-local coordinates, as a structure of arrays (vectorisable loops).
/// Buffers only grow, so a thread reuses them for every surfel without clearing or zero-filling.
struct Neighborhood {
  std::vector<float> x, y, z;  // capacity; the first n entries are the points
  std::size_t n = 0;
  /// Index of the first point of each point-grid column it was gathered from (beginColumn()), in order; the
  /// first `columns` entries are valid.
  std::vector<std::uint32_t> column_start;
  std::size_t columns = 0;
  std::size_t size() const { return n; }
  void clear() { n = columns = 0; }
  void reserve(std::size_t cap) {
    if (x.size() < cap) {
      x.resize(cap);
      y.resize(cap);
      z.resize(cap);
    }
  }
  /// Fills the room after the points with NaN up to a multiple of `multiple` points and returns that count:
  /// whole vectors for a loop that a NaN point cannot pass (every comparison with NaN is false).
  std::size_t padWithNaN(std::size_t multiple) {
    const std::size_t padded = (n + multiple - 1) / multiple * multiple;
    reserve(padded);
    for (std::size_t i = n; i < padded; ++i) x[i] = y[i] = z[i] = std::numeric_limits<float>::quiet_NaN();
    return padded;
  }
  /// Room for `points` more points and `cols` more columns (beginColumn, appendWithin).
  void ensure(std::size_t points, std::size_t cols) {
    if (x.size() < n + points) reserve(2 * (n + points));
    if (column_start.size() < columns + cols) column_start.resize(2 * (columns + cols));
  }
  /// Marks where the points of the next grid column begin (room made by ensure()).
  void beginColumn() { column_start[columns++] = static_cast<std::uint32_t>(n); }
  /// Appends the points k in [b, e) with |p_k - c|^2 <= r2, relative to c (room made by ensure()): four at a
  /// time where SSE2 is there (a group wholly inside or outside the sphere, the rule on ground sampled finer
  /// than the point-grid columns, costs one test), branch-free compaction otherwise. The same arithmetic either
  /// way: the same points.
  void appendWithin(const float* px, const float* py, const float* pz, std::uint32_t b, std::uint32_t e, float cx,
                    float cy, float cz, float r2) {
    float *ox = x.data(), *oy = y.data(), *oz = z.data();
    std::uint32_t k = b;
#if defined(__SSE2__)
    const __m128 vcx = _mm_set1_ps(cx), vcy = _mm_set1_ps(cy), vcz = _mm_set1_ps(cz), vr2 = _mm_set1_ps(r2);
    for (; k + 4 <= e; k += 4) {
      const __m128 qx = _mm_sub_ps(_mm_loadu_ps(px + k), vcx), qy = _mm_sub_ps(_mm_loadu_ps(py + k), vcy),
                   qz = _mm_sub_ps(_mm_loadu_ps(pz + k), vcz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(qx, qx), _mm_mul_ps(qy, qy)), _mm_mul_ps(qz, qz));
      const int inside = _mm_movemask_ps(_mm_cmple_ps(d2, vr2));
      if (inside == 0xF) {
        _mm_storeu_ps(ox + n, qx);
        _mm_storeu_ps(oy + n, qy);
        _mm_storeu_ps(oz + n, qz);
        n += 4;
      } else if (inside != 0) {
        alignas(16) float lx[4], ly[4], lz[4];
        _mm_store_ps(lx, qx);
        _mm_store_ps(ly, qy);
        _mm_store_ps(lz, qz);
        for (int j = 0; j < 4; ++j) {
          ox[n] = lx[j];
          oy[n] = ly[j];
          oz[n] = lz[j];
          n += (inside >> j) & 1;
        }
      }
    }
#endif
    for (; k < e; ++k) {
      const float qx = px[k] - cx, qy = py[k] - cy, qz = pz[k] - cz;
      ox[n] = qx;
      oy[n] = qy;
      oz[n] = qz;
      n += (qx * qx + qy * qy + qz * qz <= r2);
    }
  }
};

/// RANSAC's hypothesis, the plane through a, b, c: n = (b - a) x (c - a) / |(b - a) x (c - a)|, d = -n.a, with
/// the arithmetic of Eigen's cross(), norm() and dot() on 3-vectors (whose unrolled sums pair the last two terms
/// first). Returns the cross product's length (n is not finite when it is 0).
inline float planeThrough(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, float& nx,
                          float& ny, float& nz, float& d) {
  const float ux = b.x() - a.x(), uy = b.y() - a.y(), uz = b.z() - a.z();
  const float vx = c.x() - a.x(), vy = c.y() - a.y(), vz = c.z() - a.z();
  nx = uy * vz - uz * vy;
  ny = uz * vx - ux * vz;
  nz = ux * vy - uy * vx;
  const float len = std::sqrt(nx * nx + (ny * ny + nz * nz));
  nx /= len;
  ny /= len;
  nz /= len;
  d = -(nx * a.x() + (ny * a.y() + nz * a.z()));
  return len;
}

/// Least squares (PCA) plane of the points i for which use[i] != 0 (all when `use` is null).
Plane fitPlanePca(const Neighborhood& nb, const float* use = nullptr);

/// RANSAC plane (3-point hypotheses scored by MSAC's truncated quadratic cost, adaptive iteration count)
/// refined by least squares on its inliers. `seed` makes it deterministic per surfel whatever thread runs it;
/// `scratch` avoids allocations. It writes NaN into nb's room after its points (nb.padWithNaN), nothing else.
Plane fitPlaneRansac(Neighborhood& nb, const SurfelMapParams& params, std::uint64_t seed, std::vector<float>& scratch);

/// Orients n so that n_z >= 0 (ties: n_x >= 0, then n_y >= 0) and flips d with it.
void orientUp(Plane& plane);

}  // namespace surfel_nav::detail
