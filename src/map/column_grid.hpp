// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "map/large_buffer.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace surfel_nav::detail {

/// @brief Points binned into a dense 2-D grid of square columns (local frame, x and y >= 0), each column
/// sorted by z. A column holds every layer above its cell, so a query over (x, y, z-window) reaches the
/// deck of a bridge without touching the road below. Immutable after build(); queries are thread-safe.
class ColumnGrid {
public:
  /// @brief Bins `pts` (local frame, x, y >= 0) into columns of side `cell`. Deterministic: slots are
  /// ordered by (column, z, input index). @throws CloudError when more than `max_columns` columns are needed.
  void build(const std::vector<Eigen::Vector3f>& pts, float cell, std::size_t max_columns, bool keep_ids = true,
             bool keep_xy = true) {
    build(
        pts.size(), [&](std::size_t i) { return pts[i]; }, cell, max_columns, keep_ids, keep_xy);
  }

  /// @brief Same, reading point i through get(i) -> Eigen::Vector3f, so that no copy of the cloud is needed.
  /// Without `keep_ids`, id() is unavailable (saves 4 bytes a point); without `keep_xy`, point(), xs() and ys()
  /// are (8 bytes a point, for a caller that keeps its own copy in slot order).
  template <class Get>
  void build(std::size_t n, Get&& get, float cell, std::size_t max_columns, bool keep_ids, bool keep_xy = true) {
    setExtent(n, get, cell, max_columns);
    const std::size_t ncols = columns();
    // Counting sort by column over chunks of the input: each chunk's histogram, then per column the chunks'
    // first slots in chunk order, then each chunk scatters its points in input order: a stable sort, input
    // order within a column, so the same slots for any number of chunks. A chunk a thread (at most kChunks):
    // each costs a counter per column, and a sparse grid (a surfel grid of 3 M surfels over 2.5 M columns) has
    // more counters than items; fresh memory costs microseconds a page here.
    const std::int64_t chunks = n >= kChunkedFrom ? std::clamp<std::int64_t>(teamSize(), 1, kChunks) : 1;
    const auto chunkBegin = [n, chunks](std::int64_t k) { return n * static_cast<std::size_t>(k) / chunks; };
    std::vector<std::uint32_t> next;  // [chunk * ncols + column]
    reserveLarge(next, static_cast<std::size_t>(chunks) * ncols);
    next.assign(static_cast<std::size_t>(chunks) * ncols, 0);
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < chunks; ++k) {
      std::uint32_t* count = next.data() + static_cast<std::size_t>(k) * ncols;
      for (std::size_t i = chunkBegin(k); i < chunkBegin(k + 1); ++i) ++count[columnOf(get(i))];
    }
    begin_[0] = 0;
    for (std::size_t c = 0; c < ncols; ++c) {
      std::uint32_t slot = begin_[c];
      for (std::int64_t k = 0; k < chunks; ++k) {
        std::uint32_t& v = next[static_cast<std::size_t>(k) * ncols + c];
        const std::uint32_t count = v;
        v = slot;
        slot += count;
      }
      begin_[c + 1] = slot;
    }
    for (std::vector<float>* a : {&x_, &y_, &z_}) {
      if (!keep_xy && a != &z_) continue;
      reserveLarge(*a, n);
      a->resize(n);
    }
    if (keep_ids) {
      reserveLarge(ids_, n);
      ids_.resize(n);
    }
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < chunks; ++k) {
      std::uint32_t* fill = next.data() + static_cast<std::size_t>(k) * ncols;
      for (std::size_t i = chunkBegin(k); i < chunkBegin(k + 1); ++i) {
        const Eigen::Vector3f p = get(i);
        const std::uint32_t s = fill[columnOf(p)]++;
        if (keep_xy) {
          x_[s] = p.x();
          y_[s] = p.y();
        }
        z_[s] = p.z();
        if (keep_ids) ids_[s] = static_cast<std::uint32_t>(i);
      }
    }
    std::vector<std::uint32_t>().swap(next);
    sortColumnsByZ();
    buildTiles();
  }

  /// Calls f(begin, end) with the contiguous slot range of each column that the disc of radius r around
  /// (x, y) touches (forEachColumnRun's columns, one by one); ranges of long columns are cut to z in [zlo, zhi],
  /// short ones are passed whole. The caller tests the exact shape (and z).
  template <class F>
  void forEachRange(float x, float y, float r, float zlo, float zhi, F&& f) const {
    forEachColumnRun(x, y, r, [&](const std::uint32_t* starts, int count) {
      for (int k = 0; k < count; ++k) {
        std::uint32_t b = starts[k], e = starts[k + 1];
        cutToWindow(b, e, zlo, zhi);
        if (e != b) f(b, e);
      }
    });
  }

  /// The columns a disc touches, as runs of adjacent columns of one row: f(starts, count),
  /// column k of a run holding the slots [starts[k], starts[k + 1]) (k < count), uncut (cutToWindow); a row's
  /// border columns (rowColumns) are runs of their own.
  template <class F>
  void forEachColumnRun(float x, float y, float r, F&& f) const {
    if (nx_ == 0 || std::isnan(x) || std::isnan(y) || std::isnan(r)) return;  // a NaN query touches nothing
    const std::pair<int, int> sx = span(x, r, nx_), sy = span(y, r, ny_);
    const int ix0 = sx.first, ix1 = sx.second, iy0 = sy.first, iy1 = sy.second;
    const float r2 = r * r;
    const ColumnGaps g = columnGaps(ix0, ix1, x);
    for (int iy = iy0; iy <= iy1; ++iy) {
      const RowColumns w = rowColumns(iy, ix0, ix1, g, x, y, r2);
      const std::uint32_t* row = begin_.data() + static_cast<std::size_t>(iy) * nx_;
      if (w.left) f(row, 1);
      if (w.a <= w.b) f(row + w.a, w.b - w.a + 1);
      if (w.right) f(row + nx_ - 1, 1);
    }
  }

  /// Cuts the slots [b, e) of one column to z in [zlo, zhi] when the column is tall; short columns stay
  /// whole (their callers test z exactly).
  void cutToWindow(std::uint32_t& b, std::uint32_t& e, float zlo, float zhi) const {
    if (e - b <= kTall) return;
    const float* zb = std::lower_bound(z_.data() + b, z_.data() + e, zlo);
    const float* ze = std::upper_bound(zb, z_.data() + e, zhi);
    b = static_cast<std::uint32_t>(zb - z_.data());
    e = static_cast<std::uint32_t>(ze - z_.data());
  }

  /// The slots forEachRange hands over, for callers that test each slot's z, in fewer calls and with the
  /// memory fetched ahead: the columns of one row that the disc touches are adjacent in slot order, and
  /// unless one of them is tall (then each column is passed as in forEachRange) they are one range. The rows'
  /// column starts, then their slots, are prefetched before any is read: a query far from the last one
  /// waits for memory twice, not twice per row. For callers that drop every slot outside [zlo, zhi]: where no
  /// slot of the tiles the columns lie in is inside it (a state far above or below the ground), it hands
  /// over nothing.
  template <class Prefetch, class F>
  void forEachRun(float x, float y, float r, float zlo, float zhi, Prefetch&& prefetch, F&& f) const {
    if (nx_ == 0 || std::isnan(x) || std::isnan(y) || std::isnan(r)) return;
    const std::pair<int, int> sx = span(x, r, nx_), sy = span(y, r, ny_);
    const int ix0 = sx.first, ix1 = sx.second, iy0 = sy.first, iy1 = sy.second;
    if (!tilesReach(ix0, ix1, iy0, iy1, zlo, zhi)) return;
    constexpr int kRows = 4;
    if (iy1 - iy0 >= kRows) {  // a wide disc: no prefetching
      forEachRange(x, y, r, zlo, zhi, f);
      return;
    }
    const float r2 = r * r;
    const ColumnGaps g = columnGaps(ix0, ix1, x);
    RowColumns rows[kRows];
    const int nrows = iy1 - iy0 + 1;
    for (int k = 0; k < nrows; ++k) {
      const int iy = iy0 + k;
      rows[k] = rowColumns(iy, ix0, ix1, g, x, y, r2);
      __builtin_prefetch(begin_.data() + static_cast<std::size_t>(iy) * nx_ + std::min(rows[k].a, ix1));
    }
    std::uint32_t rb[kRows], re[kRows];
    for (int k = 0; k < nrows; ++k) {
      const std::size_t row = static_cast<std::size_t>(iy0 + k) * nx_;
      rb[k] = begin_[row + (rows[k].left ? 0 : rows[k].a)];
      re[k] = begin_[row + (rows[k].right ? nx_ : rows[k].b + 1)];
      prefetch(rb[k], re[k]);
    }
    for (int k = 0; k < nrows; ++k) {
      const RowColumns& w = rows[k];
      const std::size_t row = static_cast<std::size_t>(iy0 + k) * nx_;
      if (w.left) passColumn(row, zlo, zhi, f);
      if (w.a <= w.b) {
        const std::uint32_t b = begin_[row + w.a], e = begin_[row + w.b + 1];
        if (e - b <= kTall) {  // no tall column among them
          if (e != b) f(b, e);
        } else {
          for (int ix = w.a; ix <= w.b; ++ix) passColumn(row + ix, zlo, zhi, f);
        }
      }
      if (w.right) passColumn(row + nx_ - 1, zlo, zhi, f);
    }
  }

  /// Calls f(slot) for each point in the columns touched by the disc of radius r around (x, y) with z in
  /// [zlo, zhi]; the caller tests the exact shape.
  template <class F>
  void forEachNear(float x, float y, float r, float zlo, float zhi, F&& f) const {
    const auto prefetch = [this](std::uint32_t b, std::uint32_t e) { prefetchRange(z_.data(), b, e); };
    forEachRun(x, y, r, zlo, zhi, prefetch, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t s = b; s < e; ++s)
        if (z_[s] >= zlo && z_[s] <= zhi) f(s);
    });
  }

  /// Prefetches the cache lines of items [b, e) of `a` (at most 8 lines).
  template <class T>
  static void prefetchRange(const T* a, std::uint32_t b, std::uint32_t e) {
    const char* p = reinterpret_cast<const char*>(a + b);
    const char* end = reinterpret_cast<const char*>(a + e);
    for (int k = 0; k < 8 && p < end; ++k, p += 64) __builtin_prefetch(p);
  }

  std::size_t size() const { return z_.size(); }
  float cell() const { return cell_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  /// Slot range [begin, end) of column (ix, iy).
  std::uint32_t columnBegin(std::size_t c) const { return begin_[c]; }
  std::uint32_t columnEnd(std::size_t c) const { return begin_[c + 1]; }
  std::size_t columns() const { return begin_.empty() ? 0 : begin_.size() - 1; }
  Eigen::Vector3f point(std::uint32_t slot) const { return {x_[slot], y_[slot], z_[slot]}; }
  const float* xs() const { return x_.data(); }
  const float* ys() const { return y_.data(); }
  const float* zs() const { return z_.data(); }
  std::uint32_t id(std::uint32_t slot) const { return ids_[slot]; }  ///< needs build(..., keep_ids)
  /// Frees the ids (id() is unavailable after), for a caller that has copied them.
  void releaseIds() { std::vector<std::uint32_t>().swap(ids_); }

private:
  /// build() sorts clouds of this many points and more in up to kChunks chunks, in parallel (the same slots).
  static constexpr std::size_t kChunkedFrom = 65536;
  /// The threads a parallel region started here would have (1 without OpenMP).
  static int teamSize() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
  }
  static constexpr std::int64_t kChunks = 4;
  /// Columns longer than this are cut to a query's z-window by binary search; shorter ones are passed whole.
  static constexpr std::uint32_t kTall = 32;
  /// The columns [i0, i1] that [v - r, v + r] touches along an axis of n columns, clamped to the grid as the
  /// points beyond it were. In floating point before converting: a huge radius must not overflow int; NaN
  /// (inf * 0) goes below the grid, like -inf.
  std::pair<int, int> span(float v, float r, int n) const {
    const auto col = [this, n](float u) {
      // floor(g) for 0 <= g < n, without std::floor (a dozen instructions without SSE4.1): truncation is the
      // floor of a non-negative float, floor(g) >= 0 iff g >= 0, and floor(g) < n iff g < n.
      const float g = u * inv_cell_;
      if (!(g >= 0.f)) return -1;
      return g < static_cast<float>(n) ? static_cast<int>(g) : n;
    };
    return {std::clamp(col(v - r), 0, n - 1), std::clamp(col(v + r), 0, n - 1)};
  }
  /// Distance along one axis from coordinate v to the cells of index i (0 inside them).
  float gap(int i, float v) const {
    const float c0 = i * cell_;
    return std::max({0.f, c0 - v, v - (c0 + cell_)});
  }
  /// The columns of row iy in the span [ix0, ix1] that the disc of radius sqrt(r2) around (x, y) visits:
  /// [a, b] (empty when a > b), those whose cell meets the disc (in a border row: all), which are contiguous
  /// as the distance to x grows away from x's column; and the border columns 0 (`left`) and nx - 1 (`right`),
  /// visited wherever the span holds them (a point beyond the grid was clamped into them), when [a, b] does
  /// not.
  struct RowColumns {
    int a, b;
    bool left, right;
  };
  /// The squared distances along x from x to the cells of the span's columns [ix0, ix1], gap(ix, x)^2: the same
  /// for every row, so computed once a query (spans of more than kMax columns: row by row).
  struct ColumnGaps {
    static constexpr int kMax = 8;
    int ix0;
    bool cached;
    float dx2[kMax];
  };
  ColumnGaps columnGaps(int ix0, int ix1, float x) const {
    ColumnGaps g;
    g.ix0 = ix0;
    g.cached = ix1 - ix0 < ColumnGaps::kMax;
    if (g.cached)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const float dx = gap(ix, x);
        g.dx2[ix - ix0] = dx * dx;
      }
    return g;
  }
  // Always inlined: a call per row of every query's disc, where GCC's unit-growth limit otherwise decides by the
  // rest of the translation unit (surfaceNear lost 11 % when an unrelated function of its file was split in two).
  [[gnu::always_inline]] RowColumns rowColumns(int iy, int ix0, int ix1, const ColumnGaps& g, float x, float y,
                                               float r2) const {
    // Distance from (x, y) to the column's cell, per axis: columns wholly outside the disc are skipped (in a
    // border row, none).
    RowColumns w{ix0, ix1, false, false};
    if (iy != 0 && iy != ny_ - 1) {
      const float dy = gap(iy, y), dy2 = dy * dy;
      const auto culled = [&](int ix) {
        if (g.cached) return g.dx2[ix - g.ix0] + dy2 > r2;
        const float dx = gap(ix, x);
        return dx * dx + dy2 > r2;
      };
      while (w.a <= w.b && culled(w.a)) ++w.a;
      while (w.b >= w.a && culled(w.b)) --w.b;
    }
    w.left = ix0 == 0 && w.a > 0;
    w.right = ix1 == nx_ - 1 && !(w.a <= w.b && w.b == nx_ - 1) && !(w.left && nx_ == 1);
    return w;
  }

  /// Calls f(begin, end) with column c's slot range, cut to [zlo, zhi] when the column is tall.
  template <class F>
  void passColumn(std::size_t c, float zlo, float zhi, F& f) const {
    std::uint32_t b = begin_[c], e = begin_[c + 1];
    cutToWindow(b, e, zlo, zhi);
    if (e != b) f(b, e);
  }

  template <class Get>
  void setExtent(std::size_t n, Get& get, float cell, std::size_t max_columns) {
    float xmax = 0.f, ymax = 0.f;
#pragma omp parallel for schedule(static) reduction(max : xmax, ymax)
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
      const Eigen::Vector3f p = get(static_cast<std::size_t>(i));
      xmax = std::max(xmax, p.x());
      ymax = std::max(ymax, p.y());
    }
    setExtent(xmax, ymax, cell, max_columns);
  }
  /// Sizes the grid for x in [0, xmax], y in [0, ymax]; throws CloudError beyond max_columns.
  void setExtent(float xmax, float ymax, float cell, std::size_t max_columns);
  std::uint32_t columnOf(const Eigen::Vector3f& p) const {
    // Clamp in floating point before converting: a far coordinate must not overflow int.
    const int ix = static_cast<int>(std::clamp(p.x() * inv_cell_, 0.f, static_cast<float>(nx_ - 1)));
    const int iy = static_cast<int>(std::clamp(p.y() * inv_cell_, 0.f, static_cast<float>(ny_ - 1)));
    return static_cast<std::uint32_t>(static_cast<std::size_t>(iy) * nx_ + ix);
  }
  /// Sorts each column by z, stably (ties keep input order): the result does not depend on threads.
  void sortColumnsByZ();
  /// Each tile's z-range, from the sorted columns.
  void buildTiles();
  /// Whether a slot of the tiles holding columns [ix0, ix1] x [iy0, iy1] may lie in [zlo, zhi].
  bool tilesReach(int ix0, int ix1, int iy0, int iy1, float zlo, float zhi) const {
    for (int ty = iy0 / kTile; ty <= iy1 / kTile; ++ty)
      for (int tx = ix0 / kTile; tx <= ix1 / kTile; ++tx) {
        const ZRange& t = tiles_[static_cast<std::size_t>(ty) * tnx_ + tx];
        if (t.lo <= zhi && t.hi >= zlo) return true;
      }
    return false;
  }

  /// Side of a tile [columns]: the z-range of the slots of kTile x kTile columns lets a query far above or
  /// below everything there skip them (1/64 of a float pair per column).
  static constexpr int kTile = 8;
  struct ZRange {
    float lo, hi;  ///< +inf, -inf for an empty tile
  };
  int tnx_ = 0;
  std::vector<ZRange> tiles_;

  float cell_ = 1.f, inv_cell_ = 1.f;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> begin_;  // nx*ny + 1
  std::vector<float> x_, y_, z_;      // slot order, structure of arrays (z sorted within each column)
  std::vector<std::uint32_t> ids_;    // input index of each slot
};

}  // namespace surfel_nav::detail
