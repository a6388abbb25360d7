// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// White-box test of the column grid every map query walks (src/map/column_grid.hpp, compiled in) and of the
// preparation of its large buffers (src/map/large_buffer.hpp).
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "map/column_grid.hpp"
#include "map/large_buffer.hpp"

using surfel_nav::detail::ColumnGrid;

namespace {

/// The columns whose slots a walk hands over for a disc (each range mapped back to its columns), with an
/// unbounded z-window: forEachRange, forEachRun or forEachColumnRun.
enum class Walk { Range, Run, ColumnRun };
std::set<std::size_t> walked(const ColumnGrid& g, float x, float y, float r, Walk walk) {
  std::set<std::size_t> out;
  const auto add = [&](std::uint32_t b, std::uint32_t e) {
    for (std::size_t c = 0; c < g.columns(); ++c)
      if (g.columnBegin(c) < g.columnEnd(c) && g.columnBegin(c) >= b && g.columnEnd(c) <= e) out.insert(c);
  };
  const float inf = std::numeric_limits<float>::infinity();
  switch (walk) {
    case Walk::Range: g.forEachRange(x, y, r, -inf, inf, add); break;
    case Walk::Run:
      g.forEachRun(
          x, y, r, -inf, inf, [](std::uint32_t, std::uint32_t) {}, add);
      break;
    case Walk::ColumnRun:
      g.forEachColumnRun(x, y, r, [&](const std::uint32_t* starts, int count) {
        for (int k = 0; k < count; ++k) add(starts[k], starts[k + 1]);
      });
      break;
  }
  return out;
}

}  // namespace

TEST(ColumnGrid, EveryWalkVisitsTheColumnsTheDiscMeets) {
  // A 9 x 6 grid of 0.2 m columns, every column holding a point, some two; discs of radii up to two columns
  // around points inside, on column borders and beyond the grid (whose points were clamped into its border
  // columns). The three walks hand over the same columns: every column whose cell the disc meets, and of the
  // others only border columns within the disc's span (clamped: they hold what lies beyond the grid).
  std::vector<Eigen::Vector3f> pts;
  for (int iy = 0; iy < 6; ++iy)
    for (int ix = 0; ix < 9; ++ix) {
      pts.emplace_back(0.2f * ix + 0.1f, 0.2f * iy + 0.1f, 0.f);
      if ((ix + iy) % 3 == 0) pts.emplace_back(0.2f * ix + 0.05f, 0.2f * iy + 0.15f, 1.f);
    }
  ColumnGrid g;
  g.build(pts, 0.2f, 1000);
  ASSERT_EQ(g.nx(), 9);
  ASSERT_EQ(g.ny(), 6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(-0.5f, 2.3f), y(-0.5f, 1.7f), r(0.f, 0.4f);
  int culled = 0;
  for (int k = 0; k < 4000; ++k) {
    float qx = x(rng), qy = y(rng);
    if (k % 4 == 1) qx = 0.2f * static_cast<float>(rng() % 10);  // on a column border
    if (k % 4 == 2) qy = 0.2f * static_cast<float>(rng() % 7);
    const float qr = k % 5 == 0 ? 0.2f : r(rng);
    const std::set<std::size_t> by_range = walked(g, qx, qy, qr, Walk::Range);
    ASSERT_EQ(walked(g, qx, qy, qr, Walk::Run), by_range) << qx << ", " << qy << ", " << qr;
    ASSERT_EQ(walked(g, qx, qy, qr, Walk::ColumnRun), by_range) << qx << ", " << qy << ", " << qr;
    for (std::size_t c = 0; c < g.columns(); ++c) {
      const int ix = static_cast<int>(c % 9), iy = static_cast<int>(c / 9);
      // Distance from the query to the cell, in double; a margin for the grid's float arithmetic.
      const double dx = std::max({0.0, 0.2 * ix - qx, qx - 0.2 * (ix + 1)});
      const double dy = std::max({0.0, 0.2 * iy - qy, qy - 0.2 * (iy + 1)});
      const double d = std::hypot(dx, dy);
      const bool border = ix == 0 || ix == 8 || iy == 0 || iy == 5;
      if (d < qr - 1e-5) {
        EXPECT_EQ(by_range.count(c), 1u) << "missed " << c << ": " << qx << ", " << qy << ", " << qr;
      }
      if (d > qr + 1e-5 && !border) {
        EXPECT_EQ(by_range.count(c), 0u) << "extra " << c << ": " << qx << ", " << qy << ", " << qr;
      }
      culled += d > qr + 1e-5 && !border && std::abs(0.2 * ix + 0.1 - qx) < qr + 0.1 &&
                std::abs(0.2 * iy + 0.1 - qy) < qr + 0.1;
    }
  }
  EXPECT_GT(culled, 100);  // corner columns inside the disc's square but off the disc were left out
  EXPECT_TRUE(walked(g, std::nanf(""), 0.f, 0.2f, Walk::Range).empty());
  EXPECT_TRUE(walked(g, 0.f, 0.f, std::nanf(""), Walk::Run).empty());
}

// prepareLargeBuffer maps a buffer's pages ahead on the OpenMP team; it must write nothing: a buffer already
// holding data (reserveLarge on a filled vector moves its elements first) keeps every byte, whatever the
// buffer's alignment and length and however many threads prepare it.
TEST(LargeBuffer, PreparingKeepsEveryByte) {
  std::vector<std::uint8_t> bytes((std::size_t{5} << 20) + 123);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 131u + (i >> 12));
  const std::vector<std::uint8_t> expected = bytes;
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    surfel_nav::detail::prepareLargeBuffer(bytes.data() + 1, bytes.size() - 1);  // not page-aligned
    surfel_nav::detail::prepareLargeBuffer(bytes.data(), bytes.size());
    ASSERT_EQ(bytes, expected) << threads << " threads";
  }
  omp_set_num_threads(saved);

  std::vector<std::uint32_t> held(1000);
  for (std::size_t i = 0; i < held.size(); ++i) held[i] = static_cast<std::uint32_t>(3 * i + 1);
  const std::vector<std::uint32_t> before = held;
  surfel_nav::detail::reserveLarge(held, std::size_t{1} << 20);  // 4 MB: prepared
  EXPECT_GE(held.capacity(), std::size_t{1} << 20);
  EXPECT_EQ(held, before);
}

// build() sorts by column in one chunk a thread (up to four): a stable counting sort, so the slots (ids and z in
// slot order, and each column's range) are the same for any thread count, dense grids and sparse ones (more
// columns than points), with ties in z (kept in input order) and points in one column only.
TEST(ColumnGrid, SlotsDoNotDependOnTheThreadCount) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (const float cell : {0.05f, 0.5f, 5.f}) {  // 40,000 columns for 200,000 points; 400; 1
    std::vector<Eigen::Vector3f> pts(200000);
    for (std::size_t i = 0; i < pts.size(); ++i)
      pts[i] = {10.f * u(rng), 10.f * u(rng), i % 5 == 0 ? 1.f : std::round(20.f * u(rng)) / 4.f};
    const int saved = omp_get_max_threads();
    std::vector<std::uint32_t> first_ids, first_begin;
    std::vector<float> first_z;
    for (int threads : {1, 2, 3, 4, 7}) {
      omp_set_num_threads(threads);
      ColumnGrid g;
      g.build(pts, cell, std::size_t{1} << 22);
      std::vector<std::uint32_t> ids(pts.size()), begin(g.columns() + 1);
      for (std::uint32_t s = 0; s < pts.size(); ++s) ids[s] = g.id(s);
      for (std::size_t c = 0; c <= g.columns(); ++c) begin[c] = c < g.columns() ? g.columnBegin(c) : g.columnEnd(c - 1);
      const std::vector<float> z(g.zs(), g.zs() + pts.size());
      if (threads == 1) {
        first_ids = ids, first_begin = begin, first_z = z;
        // Sorted by (column, z, input index): within a column z ascends and equal z keeps the input order.
        for (std::size_t c = 0; c < g.columns(); ++c)
          for (std::uint32_t s = g.columnBegin(c) + 1; s < g.columnEnd(c); ++s)
            ASSERT_TRUE(z[s - 1] < z[s] || (z[s - 1] == z[s] && ids[s - 1] < ids[s])) << "cell " << cell;
        continue;
      }
      EXPECT_EQ(ids, first_ids) << threads << " threads, cell " << cell;
      EXPECT_EQ(begin, first_begin) << threads << " threads, cell " << cell;
      EXPECT_EQ(z, first_z) << threads << " threads, cell " << cell;
    }
    omp_set_num_threads(saved);
  }
}
