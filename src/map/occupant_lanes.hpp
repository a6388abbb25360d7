// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// SurfelMap::occupantOnSurface eight records at a time (AVX2), for the motion check's followed states.
#pragma once

#include "map/surfel_map_impl.hpp"
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {
namespace detail {

/// Whether occupantOnSurfaceLanes runs on this CPU (x86-64 with AVX2; asked once).
SURFEL_NAV_CORE_EXPORT bool haveOccupantLanes();

/// Records occupantOnSurfaceLanes holds; where the columns the r_s disc touches hold more, it answers nothing.
constexpr std::size_t kLaneRecords = 64;

/// SurfelMap::occupantOnSurface eight records at a time: the followed layer's height (`on`) and the
/// occupant on it, as the portable code gives them. The same float
/// operations in the same order as the portable code (no FMA, Eigen's order of sums), so the same answers bit
/// for bit. Returns false, writing nothing, where the records are more than kLaneRecords or the CPU lacks
/// AVX2: then the portable code answers.
bool occupantOnSurfaceLanes(const MapImpl& m, const Eigen::Vector3d& line, Eigen::Vector3d& on, SurfacePoint& occupant);

/// SurfelMap::occupant eight records at a time (every state a validity check tests): among the records whose
/// volume, `half` deep along the normal, holds p, the nearest axis, as the portable code gives it, bit for bit;
/// the records of the tiles that meet p.z +- `win` (the portable code's window). Returns false, writing
/// nothing, where those records are more than kLaneRecords or the CPU lacks AVX2.
bool occupantLanes(const MapImpl& m, const Eigen::Vector3d& p, float half, float win, SurfacePoint& occupant);

/// SurfelMap::occupant by the portable code on any CPU (the tests compare it with the lanes).
SURFEL_NAV_CORE_EXPORT SurfacePoint occupantPortable(const SurfelMap& map, const Eigen::Vector3d& p,
                                                     VolumeModel model);

/// SurfelMap::occupantOnSurface by the portable code on any CPU: what the lanes must match (the tests compare
/// the two).
SURFEL_NAV_CORE_EXPORT SurfacePoint occupantOnSurfacePortable(const SurfelMap& map, const Eigen::Vector3d& line,
                                                              Eigen::Vector3d& on);

}  // namespace detail
}  // namespace surfel_nav
