// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Which points of a neighbourhood are the surfel's own surface, and what lies above it: the rules that let
// one map hold a deck, its underside and the road below at the same x, y (README, "How it works").
#pragma once

#include <cstdint>
#include <vector>

#include "map/column_grid.hpp"
#include "map/plane_fit.hpp"

namespace surfel_nav::detail {

/// Reusable per-thread buffers of the layer rules (they only grow).
struct LayerScratch {
  std::vector<float> dist;
  std::vector<float> sorted;
  std::vector<float> cuts;  ///< per column of a neighbourhood: the distance below which its points go
  struct Point {
    float h, x, y;  ///< height along the normal above the centre, horizontal offset from it
  };
  std::vector<Point> above;
  struct HeightBin {
    float lo, hi;        ///< the lowest and highest h in the bin
    unsigned quadrants;  ///< the quadrants its points touch (lowestCeiling)
  };
  std::vector<HeightBin> bins;
  Neighborhood wide;          ///< fitOnLattice's neighbourhood
  std::vector<float> taper;   ///< its points' weights by horizontal distance
  std::vector<float> weight;  ///< taper x (within the pass's band): the last fit's
  std::vector<float> next_weight;
};

/// What dropLowerLayers() removed: points, and those of them within the fit's inlier band.
struct LayerDrop {
  std::size_t dropped = 0;
  std::size_t dropped_inliers = 0;
};

/// Removes from `nb` the points that lie under the surfel's own surface in the same column, across an empty
/// gap wider than `gap` along the plane's normal: another surface (a slab's underside, the road under a deck).
/// nb is relative to the surfel centre, its point-grid columns marked (Neighborhood::beginColumn). In each
/// column the points are split into clusters at gaps > `gap` in their signed distance to `plane`; the
/// surface's cluster is the one nearest the centre's own distance (plane.d: the centre is a point of the
/// surface); clusters below it are dropped, clusters above it are kept (walls, kerbs, overhangs: the critics
/// must see them), and columns with a single cluster (a drop-off, a step down: no surface above them) are kept
/// whole. Only neighbourhoods with a point more than `gap` below the centre are examined. Compacts `nb` in place
/// and returns how many points were dropped, and how many of them were within `inlier_band` of the plane (the
/// points that shaped the fit: a plane none of whose inliers went is still the fit of what is left).
LayerDrop dropLowerLayers(Neighborhood& nb, const Plane& plane, float gap, float inlier_band, LayerScratch& scratch);

/// dropLowerLayers' rule in one column: the distances dist[0, m) (within [lo, hi]) sorted, split into clusters
/// at steps > gap; the cluster nearest `own` (of two as near, the upper) is the surface's: its lowest distance.
/// Without sorting where enough points span few enough bins of a third of the gap (as lowestCeiling).
float surfaceClusterBottom(const float* dist, std::size_t m, float lo, float hi, float own, float gap,
                           LayerScratch& scratch);

/// The point-grid columns with an empty vertical gap of more than `min_gap` between two of their points: only
/// near such a column can a surfel have a ceiling, so the headroom is measured there alone.
class GappedColumns {
public:
  /// `radius`: how far from a point near() looks for a gapped column.
  GappedColumns(const ColumnGrid& grid, float min_gap, float radius);
  /// Whether a gapped column's cell meets the square of side 2 radius around (x, y) (local frame), to half a
  /// cell: true for every one the disc touches, and for a few beyond.
  bool near(float x, float y) const;

private:
  const ColumnGrid& grid_;
  std::vector<std::uint8_t> near_;  ///< per column, per half of its cell in x and y: a gapped column near
};

/// measureHeadroom's rule on the points `a` (h in [-gap, search], x and y round the centre): sorted by h, the
/// runs with steps <= gap; the first run after the lowest that starts more than `gap` up and has points in
/// all four quadrants is the ceiling: its lowest h, or `search` for none. The points' order does not matter.
/// Without sorting: in bins of h a third of gap wide (by h, in order; within one every step is <= gap),
/// the runs split only between bins, where the step is the next bin's lowest h minus the last one's highest,
/// the same difference the sorted points have there. Sorts a few points, or where the bins would be many more.
float lowestCeiling(std::vector<LayerScratch::Point>& a, float gap, float search, LayerScratch& scratch);

/// Free height above the surfel centre c (local frame) on `plane`'s orientation: the points of `grid` within
/// `radius` of c horizontally are sorted by height along the normal above c; the surface's own points are the
/// run from the lowest (>= -gap) with steps <= gap; the first later run past a wider gap, more than `gap` above
/// c and over c (points in all four quadrants around it; a step's upper level, on one side of its edge, is
/// not), is the ceiling. Returns its height, or `search` when there is none up to `search`.
float measureHeadroom(const ColumnGrid& grid, const Eigen::Vector3f& c, const Eigen::Vector3f& normal, float radius,
                      float gap, float search, LayerScratch& scratch);

/// The plane of a surfel on a cloud stored on a height lattice of step q (z_quantum > 0, least squares). Within
/// r_s a ramp of 5-10 deg climbs less than one step: its points are one or two terraces, whose least-squares
/// plane is as likely flat as twice as steep. Over a disc of `radius` (about 9 q: more than one riser at 5
/// deg) the staircase's plane follows the ramp. The points: per point-grid column, within `radius` of c
/// horizontally and within q + radius tan 10 deg of `initial` (c's surfel-local plane), the run between gaps
/// wider than `gap` nearest the plane (the surface's own layer, as in dropLowerLayers); weighted 1 - r^2 /
/// radius^2 by horizontal distance r (a tapered window: a riser at its rim moves the plane little); fitted,
/// then fitted again on the points within q and then 0.75 q of the last plane (a wall's foot leaves the fit).
/// Returns `initial` when a fit fails.
Plane fitOnLattice(const ColumnGrid& grid, const Eigen::Vector3f& c, const Plane& initial, float radius, float q,
                   float gap, LayerScratch& scratch);

/// The height step of a z-quantised cloud (one stored on a height or voxel grid): when the points' distinct
/// heights (to 0.1 mm) are at least 4, at least 1 cm apart, all on one lattice of step q (to 5 % of q) and
/// fill at least half of its levels over their range, returns q; otherwise 0. Reads a fixed, evenly spaced
/// sample of at most 65,536 points: deterministic.
double detectZQuantum(const float* z, std::size_t n);

}  // namespace surfel_nav::detail
