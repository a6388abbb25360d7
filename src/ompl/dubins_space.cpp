// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "ompl/dubins_space.hpp"

#include <algorithm>
#include <cmath>

namespace ob = ompl::base;

namespace surfel_nav::detail {
namespace {

using Path = ob::DubinsStateSpace::DubinsPath;
constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kEps = 1e-6;    ///< OMPL's DUBINS_EPS: a zero-length curve, the 2 pi snapping band
constexpr double kZero = -1e-7;  ///< OMPL's DUBINS_ZERO: rounding below 0 still counted as 0

/// Angle in [0, 2 pi) as OMPL 1.5 computes it: tiny negatives and values within 0.5e-6 of 2 pi become 0.
/// That snapping moves an end by up to 0.5e-6 rad * rho * p, which OMPL's own 2e-6 assertions then refuse
/// on long words: the abort this class exists to avoid.
double mod2pi(double x) {
  if (x < 0.0 && x > kZero) return 0.0;
  const double xm = x - kTwoPi * std::floor(x / kTwoPi);
  return (kTwoPi - xm < 0.5 * kEps || xm < 0.0) ? 0.0 : xm;
}

Path word(int type, double t, double p, double q) {
  return Path(ob::DubinsStateSpace::dubinsPathType[type], t, std::max(0.0, p), q);
}

/// The six candidate words for a goal at distance d (in rho) along the x axis, start heading alpha, goal
/// heading beta (Shkel & Lumelsky 2001, the formulas OMPL uses); an infeasible word has infinite length.
Path shortest(double d, double alpha, double beta) {
  if (d < kEps && std::fabs(alpha - beta) < kEps) return Path(ob::DubinsStateSpace::dubinsPathType[0], 0.0, d, 0.0);
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double cab = ca * cb + sa * sb;
  Path best;  // length: DBL_MAX
  const auto keep = [&](const Path& c) {
    if (std::isfinite(c.length()) && c.length() < best.length()) best = c;
  };
  // LSL and RSR always exist: tmp is a squared distance between circle centres, negative only by rounding.
  {  // LSL
    const double tmp = 2.0 + d * d - 2.0 * (cab - d * (sa - sb));
    const double theta = std::atan2(cb - ca, d + sa - sb);
    keep(word(0, mod2pi(-alpha + theta), std::sqrt(std::max(0.0, tmp)), mod2pi(beta - theta)));
  }
  {  // RSR
    const double tmp = 2.0 + d * d - 2.0 * (cab - d * (sb - sa));
    const double theta = std::atan2(ca - cb, d - sa + sb);
    keep(word(1, mod2pi(alpha - theta), std::sqrt(std::max(0.0, tmp)), mod2pi(-beta + theta)));
  }
  if (const double tmp = d * d - 2.0 + 2.0 * (cab - d * (sa + sb)); tmp >= kZero) {  // RSL
    const double p = std::sqrt(std::max(0.0, tmp));
    const double theta = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    keep(word(2, mod2pi(alpha - theta), p, mod2pi(beta - theta)));
  }
  if (const double tmp = -2.0 + d * d + 2.0 * (cab + d * (sa + sb)); tmp >= kZero) {  // LSR
    const double p = std::sqrt(std::max(0.0, tmp));
    const double theta = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    keep(word(3, mod2pi(-alpha + theta), p, mod2pi(-beta + theta)));
  }
  if (const double tmp = 0.125 * (6.0 - d * d + 2.0 * (cab + d * (sa - sb))); std::fabs(tmp) < 1.0) {  // RLR
    const double p = kTwoPi - std::acos(tmp);  // the middle arc of an optimal CCC word exceeds pi
    const double theta = std::atan2(ca - cb, d - sa + sb);
    const double t = mod2pi(alpha - theta + 0.5 * p);
    keep(word(4, t, p, mod2pi(alpha - beta - t + p)));
  }
  if (const double tmp = 0.125 * (6.0 - d * d + 2.0 * (cab - d * (sa - sb))); std::fabs(tmp) < 1.0) {  // LRL
    const double p = kTwoPi - std::acos(tmp);  // the middle arc of an optimal CCC word exceeds pi
    const double theta = std::atan2(-ca + cb, d + sa - sb);
    const double t = mod2pi(-alpha + theta + 0.5 * p);
    keep(word(5, t, p, mod2pi(beta - alpha - t + p)));
  }
  return best;
}

}  // namespace

DubinsSpace::DubinsPath DubinsSpace::curve(const ob::State* a, const ob::State* b) const {
  const auto* s1 = a->as<StateType>();
  const auto* s2 = b->as<StateType>();
  const double dx = s2->getX() - s1->getX(), dy = s2->getY() - s1->getY();
  const double d = std::sqrt(dx * dx + dy * dy) / rho_, th = std::atan2(dy, dx);
  return shortest(d, mod2pi(s1->getYaw() - th), mod2pi(s2->getYaw() - th));
}

double DubinsSpace::distance(const ob::State* a, const ob::State* b) const {
  if (isSymmetric_) return rho_ * std::min(curve(a, b).length(), curve(b, a).length());
  return rho_ * curve(a, b).length();
}

void DubinsSpace::interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const {
  bool first_time = true;
  DubinsPath path;
  interpolate(from, to, t, first_time, path, state);
}

void DubinsSpace::interpolate(const ob::State* from, const ob::State* to, double t, bool& first_time, DubinsPath& path,
                              ob::State* state) const {
  if (first_time) {
    if (t >= 1.0) {
      if (state != to) copyState(state, to);
      return;
    }
    if (t <= 0.0) {
      if (state != from) copyState(state, from);
      return;
    }
    path = curve(from, to);
    if (isSymmetric_) {
      DubinsPath back = curve(to, from);
      if (back.length() < path.length()) {
        back.reverse_ = true;
        path = back;
      }
    }
    first_time = false;
  }
  // OMPL's segment-by-segment interpolation; it writes `state` from `from` only, so `state` may not alias it.
  if (state == from) {
    ob::State* copy = allocState();
    copyState(copy, from);
    DubinsStateSpace::interpolate(copy, path, t, state);
    freeState(copy);
    return;
  }
  DubinsStateSpace::interpolate(from, path, t, state);
}

}  // namespace surfel_nav::detail
