// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// White-box test of the layer rules (src/map/surface_layers.hpp, compiled in): the ceiling rule of
// measureHeadroom and dropLowerLayers' rule per column find their runs of heights in bins instead of sorting
// them; they must give the sorted rules' answers, bit for bit, on every kind of column: open ground, a slab
// overhead or underneath, a step's upper level (on one side only), stacked decks, and heights whose steps fall
// on the gap itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "map/surface_layers.hpp"

using surfel_nav::detail::LayerScratch;
using surfel_nav::detail::lowestCeiling;
using surfel_nav::detail::surfaceClusterBottom;

namespace {

unsigned quadrantsOf(float x, float y) {
  return (x >= 0.f && y >= 0.f ? 1u : 0u) | (x <= 0.f && y >= 0.f ? 2u : 0u) | (x <= 0.f && y <= 0.f ? 4u : 0u) |
         (x >= 0.f && y <= 0.f ? 8u : 0u);
}

/// The rule as measureHeadroom stated it before the bins: sort by h, split at steps > gap, the first run after
/// the lowest that starts above `gap` with points in all four quadrants.
float sortedCeiling(std::vector<LayerScratch::Point> a, float gap, float search) {
  std::sort(a.begin(), a.end(), [](const LayerScratch::Point& u, const LayerScratch::Point& v) { return u.h < v.h; });
  for (std::size_t b = 1; b < a.size(); ++b) {
    if (!(a[b].h - a[b - 1].h > gap)) continue;
    std::size_t e = b + 1;
    while (e < a.size() && a[e].h - a[e - 1].h <= gap) ++e;
    unsigned quadrants = 0;
    for (std::size_t j = b; j < e; ++j) quadrants |= quadrantsOf(a[j].x, a[j].y);
    if (a[b].h > gap && quadrants == 15u) return a[b].h;
    b = e - 1;
  }
  return search;
}

/// dropLowerLayers' rule as it was stated before the bins: the column's distances sorted top down, clusters
/// split at steps > gap, the one nearest `own` (ties: the upper) is the surface's; its lowest distance.
float sortedClusterBottom(std::vector<float> d, float own, float gap, bool* tie) {
  std::sort(d.begin(), d.end(), [](float a, float b) { return a > b; });
  float best = std::numeric_limits<float>::infinity(), cut = -std::numeric_limits<float>::infinity();
  std::size_t first = 0;
  for (std::size_t j = 1; j <= d.size(); ++j) {
    if (j < d.size() && d[j - 1] - d[j] <= gap) continue;
    const float top = d[first], bottom = d[j - 1];
    const float off = own > top ? own - top : (own < bottom ? bottom - own : 0.f);
    *tie = *tie || off == best;
    if (off < best) {
      best = off;
      cut = bottom;
    }
    first = j;
  }
  return cut;
}

}  // namespace

TEST(LayerRules, CeilingFromBinsIsTheSortedRulesCeilingBitForBit) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  LayerScratch scratch;
  int ceilings = 0, open = 0, on_the_gap = 0, sorted_path = 0;
  for (int k = 0; k < 20000; ++k) {
    // The tools' gap (layer_gap_m 0.08, plus a height quantum on gridded clouds: 0.18), one whose lattice steps
    // subtract exactly (0.125), and a tiny one (too many bins: the sorting path).
    const float gap = k % 50 == 0 ? 1e-4f : (k % 3 == 0 ? 0.08f : (k % 3 == 1 ? 0.125f : 0.18f));
    const float search = 2.0f, radius = 0.3f;
    std::vector<LayerScratch::Point> pts;
    const auto add = [&](float h, float x, float y) {
      if (h >= -gap && h <= search) pts.push_back({h, x, y});
    };
    const auto around = [&] { return std::pair<float, float>(radius * unit(rng), radius * unit(rng)); };
    // The surface itself: rough ground within the gap round 0 (none in some: then the lowest run, whatever its
    // height, is still the surface's own, never a ceiling).
    const int ground = k % 5 == 0 ? 0 : 4 + static_cast<int>(rng() % 60);
    for (int i = 0; i < ground; ++i) {
      const auto [x, y] = around();
      add(0.5f * gap * unit(rng), x, y);
    }
    // Up to three levels above: a slab over the centre (all quadrants), a step's upper level (x > 0 only), or
    // levels on a lattice of step `gap` (steps of the gap itself, the rule's boundary: no split).
    const int levels = static_cast<int>(rng() % 4);
    for (int l = 0; l < levels; ++l) {
      const int kind = static_cast<int>(rng() % 3);
      const float base = 0.05f + 1.9f * 0.5f * (1.f + unit(rng));
      const int count = 1 + static_cast<int>(rng() % 40);
      for (int i = 0; i < count; ++i) {
        auto [x, y] = around();
        if (kind == 1) x = std::abs(x);
        const float h =
            kind == 2 ? gap * static_cast<float>(static_cast<int>(base / gap) + i % 4) : base + 0.02f * unit(rng);
        add(h, x, y);
      }
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    const float want = sortedCeiling(pts, gap, search);
    const float got = lowestCeiling(pts, gap, search, scratch);
    ASSERT_EQ(got, want) << "trial " << k << ", " << pts.size() << " points, gap " << gap;
    (want < search ? ceilings : open)++;
    sorted_path += pts.size() <= 32 ||
                   (search + gap) * (3.f / gap) >= static_cast<float>(std::min<std::size_t>(4 * pts.size(), 1024) - 1);
    std::vector<float> h;
    for (const auto& p : pts) h.push_back(p.h);
    std::sort(h.begin(), h.end());
    for (std::size_t i = 1; i < h.size(); ++i) on_the_gap += h[i] - h[i - 1] == gap;
  }
  // Every outcome was met, on both paths, and steps of exactly the gap (no split) occurred.
  EXPECT_GT(ceilings, 2000);
  EXPECT_GT(open, 2000);
  EXPECT_GT(sorted_path, 1000);
  EXPECT_GT(20000 - sorted_path, 5000);
  EXPECT_GT(on_the_gap, 100);
}

TEST(LayerRules, SurfaceClusterFromBinsIsTheSortedRulesClusterBitForBit) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<float> unit(-1.f, 1.f);
  LayerScratch scratch;
  int below_dropped = 0, lowest_kept = 0, sorted_path = 0, on_the_gap = 0, ties = 0;
  for (int k = 0; k < 20000; ++k) {
    const float gap = k % 50 == 0 ? 1e-4f : (k % 3 == 0 ? 0.08f : (k % 3 == 1 ? 0.125f : 0.18f));
    // One column's signed distances to a surfel's plane: its own surface round `own`, and up to three other
    // layers (a slab's other face 0.2-0.4 m down, the road under a deck, a kerb's top), some on a lattice of
    // step `gap` (steps of the gap itself: no split) and some exactly as far above `own` as others below (ties).
    std::vector<float> d;
    // Some columns hold none of the surface (at the neighbourhood's rim): then two layers can be equally near.
    const float own = k % 4 == 0 ? 0.f : 0.1f * unit(rng);
    const int surface = k % 3 == 0 ? 0 : 1 + static_cast<int>(rng() % 20);
    for (int i = 0; i < surface; ++i) d.push_back(own + 0.3f * gap * unit(rng));
    const int layers = static_cast<int>(rng() % 4);
    for (int l = 0; l < layers; ++l) {
      const int kind = static_cast<int>(rng() % 3);
      const float at = own + 2.5f * unit(rng);
      const int count = 1 + static_cast<int>(rng() % 30);
      for (int i = 0; i < count; ++i) {
        if (kind == 0)
          d.push_back(at + 0.02f * unit(rng));
        else if (kind == 1)
          d.push_back(gap * static_cast<float>(static_cast<int>(at / gap) + i % 4));
        else
          d.push_back(i % 2 ? own + std::abs(at - own) : own - std::abs(at - own));
      }
    }
    while (d.size() < 2) d.push_back(own - 1.f + 0.01f * static_cast<float>(d.size()));
    std::shuffle(d.begin(), d.end(), rng);
    const float lo = *std::min_element(d.begin(), d.end()), hi = *std::max_element(d.begin(), d.end());
    bool tie = false;
    const float want = sortedClusterBottom(d, own, gap, &tie);
    const float got = surfaceClusterBottom(d.data(), d.size(), lo, hi, own, gap, scratch);
    ASSERT_EQ(got, want) << "trial " << k << ", " << d.size() << " distances, gap " << gap;
    (want > lo ? below_dropped : lowest_kept)++;
    sorted_path +=
        d.size() <= 32 || (hi - lo) * (3.f / gap) >= static_cast<float>(std::min<std::size_t>(4 * d.size(), 1024) - 1);
    std::sort(d.begin(), d.end());
    for (std::size_t i = 1; i < d.size(); ++i) on_the_gap += d[i] - d[i - 1] == gap;
    ties += tie;
  }
  EXPECT_GT(below_dropped, 2000);
  EXPECT_GT(lowest_kept, 2000);
  EXPECT_GT(sorted_path, 2000);
  EXPECT_GT(20000 - sorted_path, 5000);
  EXPECT_GT(on_the_gap, 100);
  EXPECT_GT(ties, 200);
}
