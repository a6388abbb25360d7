// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <algorithm>
#include <vector>

#include "map/column_grid.hpp"
#include "surfel_nav/map/surfel_map.hpp"

namespace surfel_nav {

namespace detail {

/// Immutable state of a SurfelMap. Everything but `surfels`, `params`, `origin`, `stats` and the points is
/// derived by finalize().
struct MapImpl {
  SurfelMapParams params;
  MapStats stats;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Surfel> surfels;
  ColumnGrid points;  ///< original (preprocessed) points, local frame, columns of d_s (pointColumnSize)

  // Derived.
  ColumnGrid surfel_grid;  ///< elevated centres (z only: the rest is in `slots`), columns of surfaceReach()
  /// What the queries read of a surfel, one record per surfel_grid slot, in slot order: a query reads its
  /// candidates row by row of columns from contiguous memory (two records a cache line), never through the
  /// surfel index.
  struct alignas(32) SlotSurfel {
    Eigen::Vector3f centre;  ///< elevated centre, local frame
    Eigen::Vector3f normal;
    std::uint32_t id;  ///< index in surfels
  };
  std::vector<SlotSurfel> slots;
  std::vector<std::uint32_t> slot_of;  ///< surfel index -> its slot

  /// Elevated centre of surfel i, local frame (eq. 7).
  const Eigen::Vector3f& elevated(std::uint32_t i) const { return slots[slot_of[i]].centre; }
  float reach = 0.f;
  float half_thickness = 0.f;  ///< cylinder half height along the normal
  float waffle_half = 0.f;     ///< waffle half height: (floor(t / 2s) + 1/2) s
  float layer_gap = 0.f;       ///< surfaces closer than this vertically are one layer

  Eigen::Vector3f toLocal(const Eigen::Vector3d& p) const { return (p - origin).cast<float>(); }
  Eigen::Vector3d toWorld(const Eigen::Vector3f& p) const { return p.cast<double>() + origin; }

  /// Below this n_z (tilt > 78 deg) a surfel's plane is too steep to extrapolate: its layer height is its
  /// elevated centre's.
  static constexpr float kSteepLayerNormalZ = 0.2f;
  /// Height of surfel i's elevated plane at local (x, y); its elevated centre's height for steep surfels.
  float layerZ(std::uint32_t i, float x, float y) const {
    const SlotSurfel& r = slots[slot_of[i]];
    return layerZ(r.centre, r.normal, x, y);
  }
  /// The same for an elevated centre e and normal n.
  static float layerZ(const Eigen::Vector3f& e, const Eigen::Vector3f& n, float x, float y) {
    if (n.z() < kSteepLayerNormalZ) return e.z();
    return e.z() - (n.x() * (x - e.x()) + n.y() * (y - e.y())) / n.z();
  }
  /// Calls f(SlotSurfel) for each surfel whose elevated centre lies in the columns the disc of radius r around
  /// (x, y) touches, with z in [zlo, zhi] (ColumnGrid::forEachNear over the records); f tests the exact shape.
  template <class F>
  void forEachSurfelNear(float x, float y, float r, float zlo, float zhi, F&& f) const {
    forEachRecordRun(x, y, r, zlo, zhi, [&](const SlotSurfel* b, const SlotSurfel* e) {
      for (const SlotSurfel* c = b; c != e; ++c)
        if (c->centre.z() >= zlo && c->centre.z() <= zhi) f(*c);
    });
  }
  /// The same as runs of records, f(begin, end), z unchecked (ColumnGrid::forEachRun, the records prefetched):
  /// the caller drops records outside [zlo, zhi] itself (runs whose tiles lie wholly outside are not handed over).
  template <class F>
  void forEachRecordRun(float x, float y, float r, float zlo, float zhi, F&& f) const {
    const auto prefetch = [this](std::uint32_t b, std::uint32_t e) { ColumnGrid::prefetchRange(slots.data(), b, e); };
    surfel_grid.forEachRun(x, y, r, zlo, zhi, prefetch,
                           [&](std::uint32_t b, std::uint32_t e) { f(slots.data() + b, slots.data() + e); });
  }
};

/// The one door from the library's translation units into a SurfelMap's data.
struct MapAccess {
  static const MapImpl& data(const SurfelMap& map) { return *map.impl_; }
  static SurfelMap wrap(std::shared_ptr<const MapImpl> impl) { return SurfelMap(std::move(impl)); }
};

/// Derives the query structures of `impl` from its surfels and points (used by build and load): the index
/// stage of the build.
void finalize(MapImpl& impl);
/// Column side of the grid of original points: d_s, so that the uniform sampling reads its voxels straight
/// from the grid (a voxel is a z-run of one column), and the columns a neighbourhood disc touches cover it
/// tightly (corner columns are culled).
inline float pointColumnSize(const SurfelMapParams& p) { return static_cast<float>(p.sampling_voxel_m); }
/// Largest extent of a map [m]: the local frame is single precision, and beyond 100 km its resolution would
/// exceed a centimetre.
constexpr double kMaxLocalExtent = 1e5;
/// Upper bound on dense grid columns any map may allocate.
constexpr std::size_t kMaxColumns = std::size_t{1} << 28;
/// Columns a grid of n items may allocate: 16 per item, at least 4 M (16 MB), at most kMaxColumns, so that
/// a few far-apart points (or a forged file) cannot make a dense grid of gigabytes.
inline std::size_t maxColumns(std::size_t n) {
  return std::min(kMaxColumns, std::max<std::size_t>(std::size_t{1} << 22, 16 * n));
}
/// Removes non-finite points, applies voxel down-sampling and statistical outlier removal (params).
std::vector<Eigen::Vector3d> preprocess(const std::vector<Eigen::Vector3d>& in, const PreprocessParams& p,
                                        std::size_t* finite_count);
}  // namespace detail

}  // namespace surfel_nav
