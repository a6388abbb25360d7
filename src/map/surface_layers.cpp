// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/surface_layers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <functional>

#include "map/large_buffer.hpp"

namespace surfel_nav::detail {

namespace {

/// Necessary condition for a gap wider than `gap` between two consecutive values of [b, e) (range [lo, hi]):
/// bins of gap / 2 over the range leave one empty (any gap wider than `gap` holds a whole bin). Saves sorting
/// the columns of continuous ground.
bool hasEmptyBin(const float* b, const float* e, float lo, float hi, float gap) {
  const float inv = 2.f / gap;
  const float bins = std::ceil((hi - lo) * inv);
  if (!(bins <= 64.f)) return true;  // too tall to tell cheaply: sort it
  const int nb = std::max(1, static_cast<int>(bins));
  std::uint64_t mask = 0;
  for (const float* v = b; v < e; ++v) mask |= std::uint64_t{1} << std::min(nb - 1, static_cast<int>((*v - lo) * inv));
  const std::uint64_t full = nb == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << nb) - 1;
  return mask != full;
}

/// The span (in bins of a third of the gap) up to which m heights are binned rather than sorted: bins cost
/// about as much as points, and a few points sort faster than they fill bins.
float binsFor(std::size_t m) {
  constexpr std::size_t kFewPoints = 32, kBinsPerPoint = 4, kMaxBins = 1024;
  return m <= kFewPoints ? 0.f : static_cast<float>(std::min(kBinsPerPoint * m, kMaxBins) - 1);
}

}  // namespace

float surfaceClusterBottom(const float* dist, std::size_t m, float lo, float hi, float own, float gap,
                           LayerScratch& s) {
  float best = std::numeric_limits<float>::infinity(), cut = -std::numeric_limits<float>::infinity();
  const auto consider = [&](float top, float bottom) {
    const float off = own > top ? own - top : (own < bottom ? bottom - own : 0.f);
    if (off < best) {  // strict: of two equally near clusters the upper one is the surface
      best = off;
      cut = bottom;
    }
  };
  const float inv = 3.f / gap, span = (hi - lo) * inv;
  if (span < binsFor(m)) {
    // In bins a third of the gap wide (in order of distance; within one every step is <= gap), a cluster
    // ends only where the next bin's highest distance is more than `gap` below the last one's lowest: the
    // difference the sorted distances have there. No sorting.
    const std::size_t bins = static_cast<std::size_t>(span) + 1;
    s.bins.assign(bins, {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), 0u});
    for (std::size_t i = 0; i < m; ++i) {
      LayerScratch::HeightBin& bin = s.bins[std::min(bins - 1, static_cast<std::size_t>((dist[i] - lo) * inv))];
      bin.lo = dist[i] < bin.lo ? dist[i] : bin.lo;
      bin.hi = dist[i] > bin.hi ? dist[i] : bin.hi;
    }
    float top = hi, bottom = hi;
    for (std::size_t j = bins; j-- > 0;) {
      const LayerScratch::HeightBin& bin = s.bins[j];
      if (!(bin.lo <= bin.hi)) continue;  // empty
      if (bottom - bin.hi > gap) {
        consider(top, bottom);
        top = bin.hi;
      }
      bottom = bin.lo;
    }
    consider(top, bottom);
  } else {
    // A column's points are z-sorted, so its distances are nearly sorted too: insertion sort, top down, in
    // about linear time.
    s.sorted.resize(m);
    float* sorted = s.sorted.data();
    for (std::size_t i = 0; i < m; ++i) {
      const float v = dist[m - 1 - i];
      std::size_t j = i;
      for (; j > 0 && sorted[j - 1] < v; --j) sorted[j] = sorted[j - 1];
      sorted[j] = v;
    }
    std::size_t first = 0;
    for (std::size_t j = 1; j <= m; ++j) {
      if (j < m && s.sorted[j - 1] - s.sorted[j] <= gap) continue;
      consider(s.sorted[first], s.sorted[j - 1]);
      first = j;
    }
  }
  return cut;
}

LayerDrop dropLowerLayers(Neighborhood& nb, const Plane& plane, float gap, float inlier_band, LayerScratch& s) {
  LayerDrop r;
  const std::size_t n = nb.size();
  if (n < 2) return r;
  const float nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z(), d = plane.d;
  const float *x = nb.x.data(), *y = nb.y.data(), *z = nb.z.data();
  s.dist.resize(n);
  float* dist = s.dist.data();
  // Only points more than one gap below the centre (the origin of nb's frame, a point of the surface) can be
  // another surface's: most surfels stop here, after one vectorised pass.
  const float own = d;  // the centre's signed distance to the plane
  float lowest = std::numeric_limits<float>::infinity();
#pragma omp simd reduction(min : lowest)
  for (std::size_t i = 0; i < n; ++i) {
    dist[i] = nx * x[i] + ny * y[i] + nz * z[i] + d;
    lowest = dist[i] < lowest ? dist[i] : lowest;  // not std::min: see CostCritics::measure
  }
  if (!(lowest < own - gap)) return r;

  // Per column: the cut below which its points go (-inf: none go).
  s.sorted.clear();
  const std::uint32_t* column_start = nb.column_start.data();
  const std::size_t columns = nb.columns;
  constexpr float kKeepAll = -std::numeric_limits<float>::infinity();
  bool any_cut = false;
  s.cuts.assign(columns, kKeepAll);
  for (std::size_t k = 0; k < columns; ++k) {
    const std::uint32_t b = column_start[k], e = k + 1 < columns ? column_start[k + 1] : static_cast<std::uint32_t>(n);
    if (e - b < 2) continue;
    float lo = dist[b], hi = dist[b];
    for (std::uint32_t i = b + 1; i < e; ++i) {
      lo = dist[i] < lo ? dist[i] : lo;
      hi = dist[i] > hi ? dist[i] : hi;
    }
    if (hi - lo <= gap || !(lo < own - gap)) continue;            // one cluster, or nothing a gap below the centre
    if (!hasEmptyBin(dist + b, dist + e, lo, hi, gap)) continue;  // no gap wider than `gap`: one cluster
    const float cut = surfaceClusterBottom(dist + b, e - b, lo, hi, own, gap, s);
    if (!(cut > lo)) continue;  // the surface is the lowest cluster: nothing below it
    s.cuts[k] = cut;
    any_cut = true;
    for (std::uint32_t i = b; i < e; ++i)
      if (dist[i] < cut) {
        ++r.dropped;
        r.dropped_inliers += std::abs(dist[i]) <= inlier_band;
      }
  }
  if (!any_cut) return r;
  // Compact in place, keeping the column order and the column starts consistent.
  std::uint32_t* starts = nb.column_start.data();
  std::size_t out = 0;
  float *ox = nb.x.data(), *oy = nb.y.data(), *oz = nb.z.data();
  for (std::size_t k = 0; k < columns; ++k) {
    const std::uint32_t b = starts[k], e = k + 1 < columns ? starts[k + 1] : static_cast<std::uint32_t>(n);
    starts[k] = static_cast<std::uint32_t>(out);
    const float cut = s.cuts[k];
    for (std::uint32_t i = b; i < e; ++i) {
      if (dist[i] < cut) continue;
      ox[out] = ox[i];
      oy[out] = oy[i];
      oz[out] = oz[i];
      ++out;
    }
  }
  nb.n = out;
  return r;
}

GappedColumns::GappedColumns(const ColumnGrid& grid, float min_gap, float radius) : grid_(grid) {
  const int nx = grid.nx(), ny = grid.ny();
  const std::size_t columns = grid.columns();
  // Three bytes a column (7.5 MB for a 10 M-point cloud), prepared on the team (reserveLarge) before the
  // serial fills.
  std::vector<std::uint8_t> gapped;
  reserveLarge(gapped, columns);
  gapped.assign(columns, 0);
  const float* z = grid.zs();
#pragma omp parallel for schedule(static)
  for (std::int64_t col = 0; col < static_cast<std::int64_t>(columns); ++col)
    for (std::uint32_t k = grid.columnBegin(col) + 1; k < grid.columnEnd(col); ++k)
      if (z[k] - z[k - 1] > min_gap) {
        gapped[col] = 1;
        break;
      }
  // near() asks whether a gapped column's cell meets the square of side 2 radius around (x, y). For x in
  // one half hx of column ix's cell those are the columns [ix + lo, ix + hi] of range(hx), and the same for
  // y: bit hx + 2 hy of a cell says whether one is gapped (max filters along x, then y).
  const double reach = radius / grid.cell();
  const auto range = [reach](int half) {  // offsets of the columns met from the cell's half `half`
    return std::pair<int, int>(static_cast<int>(std::floor(0.5 * half - reach)),
                               static_cast<int>(std::ceil(0.5 * (half + 1) + reach)) - 1);
  };
  std::vector<std::uint8_t> along_x;  // bit h: a gapped column in row iy within range(h) of ix
  reserveLarge(along_x, columns);
  along_x.assign(columns, 0);
#pragma omp parallel for schedule(static)
  for (int iy = 0; iy < ny; ++iy) {
    const std::uint8_t* row = gapped.data() + static_cast<std::size_t>(iy) * nx;
    std::uint8_t* out = along_x.data() + static_cast<std::size_t>(iy) * nx;
    for (int ix = 0; ix < nx; ++ix) {
      if (!row[ix]) continue;
      for (int h = 0; h < 2; ++h) {  // column ix is met from cell j when ix - j is in range(h)
        const auto [lo, hi] = range(h);
        for (int j = std::max(0, ix - hi); j <= std::min(nx - 1, ix - lo); ++j)
          out[j] |= static_cast<std::uint8_t>(1u << h);
      }
    }
  }
  reserveLarge(near_, columns);
  near_.assign(columns, 0);
#pragma omp parallel for schedule(static)
  for (int iy = 0; iy < ny; ++iy) {
    std::uint8_t* out = near_.data() + static_cast<std::size_t>(iy) * nx;
    for (int h = 0; h < 2; ++h) {
      const auto [lo, hi] = range(h);
      for (int j = std::max(0, iy + lo); j <= std::min(ny - 1, iy + hi); ++j) {
        const std::uint8_t* row = along_x.data() + static_cast<std::size_t>(j) * nx;
        for (int ix = 0; ix < nx; ++ix) out[ix] |= static_cast<std::uint8_t>(row[ix] << (2 * h));
      }
    }
  }
}

bool GappedColumns::near(float x, float y) const {
  const float inv = 1.f / grid_.cell();
  const float fx = std::clamp(x * inv, 0.f, static_cast<float>(grid_.nx()) - 0.25f);
  const float fy = std::clamp(y * inv, 0.f, static_cast<float>(grid_.ny()) - 0.25f);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  const unsigned hx = fx - static_cast<float>(ix) >= 0.5f ? 1u : 0u, hy = fy - static_cast<float>(iy) >= 0.5f ? 1u : 0u;
  // bit hx + 2 hy: a gapped column in both the x-range of x's half and the y-range of y's half
  return (near_[static_cast<std::size_t>(iy) * grid_.nx() + ix] >> (hx + 2 * hy) & 1u) != 0;
}

namespace {
/// Bit q of the quadrants around the centre that (x, y) touches (on an axis: both sides).
unsigned quadrantsOf(float x, float y) {
  return (x >= 0.f && y >= 0.f ? 1u : 0u) | (x <= 0.f && y >= 0.f ? 2u : 0u) | (x <= 0.f && y <= 0.f ? 4u : 0u) |
         (x >= 0.f && y <= 0.f ? 8u : 0u);
}
}  // namespace

float measureHeadroom(const ColumnGrid& grid, const Eigen::Vector3f& c, const Eigen::Vector3f& normal, float radius,
                      float gap, float search, LayerScratch& s) {
  // Steep faces (over 60 deg) have no "above": their tilt already rules them out.
  if (normal.z() < 0.5f) return search;
  const float *px = grid.xs(), *py = grid.ys(), *pz = grid.zs();
  // A ceiling is more than `gap` above c along the normal, so its points within `radius` rise at least `lift`
  // above c. Columns are z-sorted: open ground costs one comparison per column.
  const float lift = (gap - radius * normal.head<2>().norm()) / normal.z();
  const float zlo = c.z() - gap - radius, zhi = c.z() + search + radius, r2 = radius * radius;
  // One pass over the columns gathers the points and tells whether every quadrant has one more than `gap`
  // above c (without, there is no ceiling: sloping or open ground).
  unsigned high = 0;
  s.above.clear();
  grid.forEachRange(c.x(), c.y(), radius, zlo, zhi, [&](std::uint32_t b, std::uint32_t e) {
    if (!(pz[e - 1] > c.z() + lift)) return;
    for (std::uint32_t k = b; k < e; ++k) {
      const float qx = px[k] - c.x(), qy = py[k] - c.y();
      if (qx * qx + qy * qy > r2) continue;
      const float h = normal.x() * qx + normal.y() * qy + normal.z() * (pz[k] - c.z());
      if (!(h >= -gap && h <= search)) continue;
      if (h > gap) high |= quadrantsOf(qx, qy);  // a ceiling needs all four (below)
      s.above.push_back({h, qx, qy});
    }
  });
  if (high != 15u) return search;
  return lowestCeiling(s.above, gap, search, s);
}

float lowestCeiling(std::vector<LayerScratch::Point>& a, float gap, float search, LayerScratch& s) {
  // Bins of a third of the gap from -gap: a bin spans gap / 3 plus rounding, so steps within one are <= gap.
  const float inv = 3.f / gap, span = (search + gap) * inv;
  if (span >= 0.f && span < binsFor(a.size())) {
    const std::size_t bins = static_cast<std::size_t>(span) + 1;
    s.bins.assign(bins, {std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), 0u});
    for (const LayerScratch::Point& p : a) {  // floor((h + gap) * inv), monotone in h: bins in h order
      LayerScratch::HeightBin& b =
          s.bins[std::min(bins - 1, static_cast<std::size_t>(std::max((p.h + gap) * inv, 0.f)))];
      b.lo = p.h < b.lo ? p.h : b.lo;
      b.hi = p.h > b.hi ? p.h : b.hi;
      b.quadrants |= quadrantsOf(p.x, p.y);
    }
    std::size_t runs = 0;  // begun so far; the first is the surface's own
    float last = -std::numeric_limits<float>::infinity(), run_lo = 0.f;
    unsigned run_quadrants = 0;
    const auto ceiling = [&] { return runs > 1 && run_lo > gap && run_quadrants == 15u; };
    for (const LayerScratch::HeightBin& b : s.bins) {
      if (!(b.lo <= b.hi)) continue;  // empty
      if (b.lo - last > gap) {        // a run begins (always at the first bin): is the one before a ceiling?
        if (ceiling()) return run_lo;
        ++runs;
        run_lo = b.lo;
        run_quadrants = 0;
      }
      run_quadrants |= b.quadrants;
      last = b.hi;
    }
    return ceiling() ? run_lo : search;
  }
  const auto lower = [](const LayerScratch::Point& u, const LayerScratch::Point& v) { return u.h < v.h; };
  if (a.size() > 32) {
    std::sort(a.begin(), a.end(), lower);
  } else {  // a few points: sorted in place
    for (std::size_t k = 1; k < a.size(); ++k) {
      const LayerScratch::Point p = a[k];
      std::size_t j = k;
      for (; j > 0 && lower(p, a[j - 1]); --j) a[j] = a[j - 1];
      a[j] = p;
    }
  }
  // The surface's own points are the run from the lowest with steps <= gap. Past a wider gap, more than `gap`
  // above c, a run of points is a ceiling if it lies over c: it has points in all four quadrants around c,
  // so c is inside it. The upper level of a step lies on one side of the step's edge, so it never does.
  for (std::size_t b = 1; b < a.size(); ++b) {
    if (!(a[b].h - a[b - 1].h > gap)) continue;  // b starts a run
    std::size_t e = b + 1;
    while (e < a.size() && a[e].h - a[e - 1].h <= gap) ++e;
    unsigned quadrants = 0;
    for (std::size_t j = b; j < e; ++j) quadrants |= quadrantsOf(a[j].x, a[j].y);
    if (a[b].h > gap && quadrants == 15u) return a[b].h;
    b = e - 1;
  }
  return search;
}

Plane fitOnLattice(const ColumnGrid& grid, const Eigen::Vector3f& c, const Plane& initial, float radius, float q,
                   float gap, LayerScratch& s) {
  constexpr float kInitialTiltError = 0.1763f;  // tan 10 deg: how far the r_s plane can lean off the ramp
  const float band0 = q + radius * kInitialTiltError;
  const float *px = grid.xs(), *py = grid.ys(), *pz = grid.zs();
  const float nx = initial.normal.x(), ny = initial.normal.y(), nz = initial.normal.z(), d0 = initial.d;
  const float r2 = radius * radius, reach = radius + band0;
  Neighborhood& w = s.wide;
  w.clear();
  const auto append = [&](float qx, float qy, float qz) {
    if (w.x.size() == w.n) w.reserve(2 * w.n + 256);
    w.x[w.n] = qx;
    w.y[w.n] = qy;
    w.z[w.n] = qz;
    ++w.n;
  };
  const auto column = [&](std::uint32_t b, std::uint32_t e) {
    if (e - b == 1) {  // one point (a voxel map's column): its own run
      const float qx = px[b] - c.x(), qy = py[b] - c.y(), qz = pz[b] - c.z();
      if (qx * qx + qy * qy <= r2 && std::abs(nx * qx + ny * qy + nz * qz + d0) <= band0) append(qx, qy, qz);
      return;
    }
    // The column's points near the plane, bottom up, split into runs at gaps wider than `gap`: the run with
    // the point nearest the plane is the surface's.
    std::uint32_t run_b = e, best_b = e, best_e = e, last = e;
    float best = std::numeric_limits<float>::infinity(), run_best = best;
    const auto close = [&](std::uint32_t end) {
      if (run_b != e && run_best < best) {
        best = run_best;
        best_b = run_b;
        best_e = end;
      }
    };
    for (std::uint32_t k = b; k < e; ++k) {
      const float qx = px[k] - c.x(), qy = py[k] - c.y(), qz = pz[k] - c.z();
      if (qx * qx + qy * qy > r2) continue;
      const float dist = std::abs(nx * qx + ny * qy + nz * qz + d0);
      if (dist > band0) continue;
      if (run_b == e || pz[k] - pz[last] > gap) {
        close(last + 1);
        run_b = k;
        run_best = dist;
      }
      run_best = std::min(run_best, dist);
      last = k;
    }
    close(last + 1);
    if (best_b == e) return;
    for (std::uint32_t k = best_b; k < best_e; ++k) {
      const float qx = px[k] - c.x(), qy = py[k] - c.y(), qz = pz[k] - c.z();
      if (qx * qx + qy * qy > r2 || std::abs(nx * qx + ny * qy + nz * qz + d0) > band0) continue;
      append(qx, qy, qz);
    }
  };
  grid.forEachRange(c.x(), c.y(), radius, c.z() - reach, c.z() + reach, column);
  const std::size_t n = w.n;
  s.taper.resize(n);
  s.weight.resize(n);
  s.next_weight.resize(n);
  const float inv_r2 = 1.f / r2;
  const float *x = w.x.data(), *y = w.y.data(), *z = w.z.data();
  float* taper = s.taper.data();
  for (std::size_t i = 0; i < n; ++i) taper[i] = 1.f - (x[i] * x[i] + y[i] * y[i]) * inv_r2;
  Plane plane = initial;
  bool fitted = false;
  for (const float band : {band0, q, 0.75f * q}) {
    const float mx = plane.normal.x(), my = plane.normal.y(), mz = plane.normal.z(), md = plane.d;
    float* u = s.next_weight.data();
    for (std::size_t i = 0; i < n; ++i)
      u[i] = std::abs(mx * x[i] + my * y[i] + mz * z[i] + md) <= band ? taper[i] : 0.f;
    // The same points as the last fit give the same plane.
    if (fitted && std::equal(s.next_weight.begin(), s.next_weight.end(), s.weight.begin())) break;
    s.weight.swap(s.next_weight);
    const Plane next = fitPlanePca(w, s.weight.data());
    if (!next.ok) return initial;
    plane = next;
    fitted = true;
  }
  return plane;
}

double detectZQuantum(const float* z, std::size_t n) {
  constexpr std::size_t kSample = 65536;
  constexpr double kMerge = 1e-4, kMinStep = 0.01, kLatticeTolerance = 0.05;
  if (n < 4) return 0.0;
  const std::size_t stride = std::max<std::size_t>(1, n / kSample);
  // The sorted distinct heights (to kMerge) of every `step`-th point, and their smallest spacing.
  std::vector<float> v;
  std::vector<double> levels;
  const auto measure = [&](std::size_t step) {
    v.clear();
    v.reserve(n / step + 1);
    for (std::size_t i = 0; i < n; i += step) v.push_back(z[i]);
    std::sort(v.begin(), v.end());
    levels.clear();
    for (const float h : v)
      if (levels.empty() || h - levels.back() > kMerge) levels.push_back(h);
    double q = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < levels.size(); ++k) q = std::min(q, levels[k] - levels[k - 1]);
    return q;
  };
  // First about 2,048 of the sample's points (a subset of it): when its heights are already closer than half the
  // smallest step, so are the sample's, and a continuous cloud is told in a fraction of the sort.
  constexpr std::size_t kQuick = 2048;
  if ((n + stride - 1) / stride > 4 * kQuick && !(measure(stride * ((n / stride) / kQuick)) >= 0.5 * kMinStep))
    return 0.0;
  const double q = measure(stride);
  if (levels.size() < 4) return 0.0;
  if (!(q >= kMinStep)) return 0.0;
  for (std::size_t k = 1; k < levels.size(); ++k) {
    const double g = levels[k] - levels[k - 1];
    if (std::abs(g - std::round(g / q) * q) > kLatticeTolerance * q) return 0.0;
  }
  const double slots = std::round((levels.back() - levels.front()) / q) + 1.0;
  if (2.0 * static_cast<double>(levels.size()) < slots) return 0.0;
  return q;
}

}  // namespace surfel_nav::detail
