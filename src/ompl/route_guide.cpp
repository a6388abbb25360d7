// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/route_guide.hpp"

#include <algorithm>
#include <cmath>

#include "surfel_nav/errors.hpp"

namespace surfel_nav {
namespace {
/// Surfels gathered around each surfel of the route: a disc of 1 m holds about 80 at d_s = 0.2 m.
constexpr std::size_t kTubeNeighbours = 256;
/// Route surfels either side of one that give its heading (about 1 m at d_s = 0.2 m).
constexpr std::size_t kHeadingSpan = 5;
}  // namespace

RouteGuide::RouteGuide(const SurfelMap& map, const std::vector<std::uint32_t>& route, double radius_m, double window_m,
                       const std::function<bool(std::uint32_t)>& allows)
    : radius_(radius_m), window_(window_m) {
  if (route.empty()) throw ParameterError("RouteGuide: the route is empty");
  if (!(radius_m > 0.0) || !(window_m > 0.0))
    throw ParameterError("RouteGuide: the tube's radius and window must be > 0");
  std::vector<std::uint8_t> in_tube(map.size(), 0);
  double arc = 0.0;
  for (std::size_t k = 0; k < route.size(); ++k) {
    const Eigen::Vector3d here = map.elevatedPosition(route[k]);
    if (k > 0) arc += (here - map.elevatedPosition(route[k - 1])).norm();
    // The heading over a few surfels either side: neighbouring centres zigzag by up to 30 degrees.
    const Eigen::Vector3d a = map.elevatedPosition(route[k >= kHeadingSpan ? k - kHeadingSpan : 0]);
    const Eigen::Vector3d b = map.elevatedPosition(route[std::min(k + kHeadingSpan, route.size() - 1)]);
    const float heading = static_cast<float>(std::atan2(b.y() - a.y(), b.x() - a.x()));
    for (std::uint32_t j : map.nearestSurfels(here, kTubeNeighbours, radius_m))
      if (!in_tube[j] && allows(j)) {
        in_tube[j] = 1;
        tube_.push_back({j, static_cast<float>(arc), heading});
      }
  }
  length_ = arc;

  // Arcs grow along the route, so tube_ is already sorted by arc.
  by_surfel_.resize(tube_.size());
  for (std::size_t k = 0; k < tube_.size(); ++k) by_surfel_[k] = static_cast<std::uint32_t>(k);
  std::sort(by_surfel_.begin(), by_surfel_.end(),
            [&](std::uint32_t x, std::uint32_t y) { return tube_[x].surfel < tube_[y].surfel; });
}

std::uint32_t RouteGuide::draw(double u, double* heading) const {
  const double p = progress();
  const auto byArc = [](const Entry& e, double v) { return e.arc < v; };
  auto lo = std::lower_bound(tube_.begin(), tube_.end(), p - radius_, byArc);
  auto hi = std::lower_bound(lo, tube_.end(), p + window_, byArc);
  if (hi == lo) lo = tube_.begin(), hi = tube_.end();  // nothing in the window (cannot happen past the start)
  const auto n = static_cast<std::size_t>(hi - lo);
  const Entry& e = *(lo + static_cast<std::ptrdiff_t>(std::min(n - 1, static_cast<std::size_t>(u * n))));
  if (heading) *heading = e.heading;
  return e.surfel;
}

void RouteGuide::reached(std::uint32_t i) const {
  const auto it = std::lower_bound(by_surfel_.begin(), by_surfel_.end(), i,
                                   [&](std::uint32_t k, std::uint32_t s) { return tube_[k].surfel < s; });
  if (it == by_surfel_.end() || tube_[*it].surfel != i) return;  // off the tube
  const float arc = tube_[*it].arc;
  float seen = progress_.load(std::memory_order_relaxed);
  while (arc > seen && !progress_.compare_exchange_weak(seen, arc, std::memory_order_relaxed)) {}
}

}  // namespace surfel_nav
