// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/ompl/export.hpp"

namespace surfel_nav {

/// @brief Where a tree grown from the start should sample next on a long or narrow route to the goal: a tube
/// of surfels around a route (Traversability::route, start to goal), and a window of it that moves ahead as the
/// tree does.
///
/// A single tree extends its nearest node towards each sample. On a route that winds (a spiral ramp, a corridor
/// turning back, stacked levels), a sample far ahead along the route is nearest to a tree node on the level
/// below it or behind a wall, so the extension fails; only samples a few metres past the tree's frontier extend
/// it. The guide therefore draws from the part of the tube within `window_m` past the route's furthest point
/// any valid motion has reached (reached(), called by SurfelMotionValidator), and a little behind it.
///
/// Each tube surfel carries the route's heading where the route first comes within the tube's radius of it:
/// OMPL's SE2 metric counts heading, so samples heading along the route stay nearer the nodes along it.
/// Thread-safe: the progress is one atomic; everything else is immutable after construction.
class SURFEL_NAV_OMPL_EXPORT RouteGuide {
public:
  /// @param route   surfel indices from the start's to the goal's (non-empty).
  /// @param radius_m the tube's radius (3-D, around each surfel of the route).
  /// @param window_m how far past the progress the draws reach along the route; infinity: the whole tube (for
  ///        roadmap planners, whose progress nobody reports).
  /// @param allows  which surfels the tube may hold (the sampled region).
  RouteGuide(const SurfelMap& map, const std::vector<std::uint32_t>& route, double radius_m, double window_m,
             const std::function<bool(std::uint32_t)>& allows);

  bool empty() const { return tube_.empty(); }
  std::size_t size() const { return tube_.size(); }
  /// Length of the route [m] (along its surfels' elevated centres).
  double length() const { return length_; }
  /// The route's furthest point reached so far [m along the route].
  double progress() const { return progress_.load(std::memory_order_relaxed); }
  /// A tube surfel drawn from u in [0, 1) uniformly in the window [progress - radius, progress + window];
  /// `heading` is set to the route's heading there.
  std::uint32_t draw(double u, double* heading) const;
  /// A valid motion has reached surfel `i`: the progress becomes the arc length of `i` when that is further.
  void reached(std::uint32_t i) const;

private:
  struct Entry {
    std::uint32_t surfel;
    float arc;      // [m] along the route where it first comes within the radius
    float heading;  // [rad]
  };
  std::vector<Entry> tube_;               // sorted by arc
  std::vector<std::uint32_t> by_surfel_;  // tube_ positions sorted by surfel index
  double length_ = 0.0, radius_ = 0.0, window_ = 0.0;
  mutable std::atomic<float> progress_{0.0f};
};

}  // namespace surfel_nav
