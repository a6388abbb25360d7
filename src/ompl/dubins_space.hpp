// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <ompl/base/spaces/DubinsStateSpace.h>

namespace surfel_nav::detail {

/// @brief OMPL's Dubins space (forward only, minimum turning radius rho) with the curve itself computed here.
///
/// OMPL 1.5's DubinsStateSpace checks each candidate word with `assert`s at a fixed 1e-6 tolerance, and
/// Debian builds OMPL with assertions on: on some long curves rounding exceeds the tolerance and the assertion
/// aborts the whole process from inside a planner. This class computes the same six words (Shkel & Lumelsky's
/// LSL, RSR, RSL, LSR, RLR, LRL) in double precision with no assertion, and keeps OMPL's path type, its
/// interpolation and its asymmetric distance, so planners see exactly OMPL's Dubins space otherwise.
/// Thread safety: stateless apart from rho; every method is const and reentrant.
class DubinsSpace : public ompl::base::DubinsStateSpace {
public:
  explicit DubinsSpace(double turning_radius) : DubinsStateSpace(turning_radius, false) {}

  /// Shortest Dubins curve from `a` to `b`, lengths in units of rho (OMPL's convention).
  DubinsPath curve(const ompl::base::State* a, const ompl::base::State* b) const;

  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t, bool& first_time,
                   DubinsPath& path, ompl::base::State* state) const override;
};

}  // namespace surfel_nav::detail
