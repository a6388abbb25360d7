// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "surfel_nav/map/surfel.hpp"
#include "surfel_nav/map/surfel_map_params.hpp"
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

namespace detail {
struct MapImpl;    // the map's data (src/map/surfel_map_impl.hpp)
struct MapAccess;  // how the library's own translation units reach it
}  // namespace detail

/// @brief What a build saw and produced.
struct MapStats {
  std::size_t points_in = 0;    ///< Points handed to the build.
  std::size_t points_used = 0;  ///< After removing non-finite points and the optional preprocessing.
  std::size_t surfels = 0;
  std::size_t traversable = 0;
  std::size_t too_few_points = 0;  ///< Surfels with fewer than `min_neighbors` neighbours.
  std::size_t max_layers = 0;      ///< Most separate surfaces (tilt <= 45 deg) over one column of the map.
  /// Height step of a z-quantised cloud (stored on a height or voxel grid), detected by the build; 0 if the
  /// heights are not on a lattice of >= 1 cm, or on one coarser than `neighbor_radius_m` (flat surfaces at exact
  /// heights, such as a simulated building's floors). The RANSAC threshold is at least 0.75 of it (README).
  double z_quantum_m = 0.0;
  double build_seconds = 0.0;  ///< Wall time of the build; 0 for a map read by load().
};

/// @brief Progress of SurfelMap::build: the current phase ("preprocessing", "gridding", "sampling",
/// "fitting", "finalizing") and an estimate of the fraction of the whole build done, in [0, 1],
/// non-decreasing, 1 last. Called on the thread that called build(), never concurrently, at most about 60
/// times per build (the fitting phase in up to 50 steps). To cancel a build, throw from it: build() stops
/// there and rethrows, with nothing left behind.
using BuildProgress = std::function<void(const char* phase, double fraction)>;

/// @brief Where a query met the elevated surfel layer.
struct SurfacePoint {
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t surfel = kNone;                        ///< Index into SurfelMap::surfels().
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< On the surfel's elevated plane, at the query x, y.
  double lateral_m = 0.0;                              ///< Horizontal distance of the query from the elevated centre.
  double offset_m = 0.0;                               ///< Query z minus `position.z()` (signed, vertical).
  explicit operator bool() const { return surfel != kNone; }
};

/// @brief How the occupancy volume of a surfel is tested along its normal (paper Fig. "waffle").
enum class VolumeModel : std::uint8_t {
  Waffle,    ///< Stacked discs every s_size; each disc stands for a slab s_size thick.
  Cylinder,  ///< The exact limit of the waffle as s_size -> 0: |offset| <= thickness / 2.
};

/// @brief A surfel map of a point cloud: surfels with critics and costs, their elevated layer and occupancy
/// volume, and multi-layer spatial queries (paper Sec. III-A).
///
/// Coordinates in and out are world coordinates [m]; internally points are stored relative to `origin()`
/// (the floor of the cloud's minimum corner) in single precision, so maps in UTM coordinates keep
/// centimetre precision. A built map is immutable: every const method is safe to call from many threads at
/// once, and copies share the immutable data. The same cloud and parameters give the same map, bit for bit,
/// whatever the thread count.
class SURFEL_NAV_CORE_EXPORT SurfelMap {
public:
  /// An empty map (no surfel); build(), fromFile() or load() make a real one.
  SurfelMap();

  /// @brief Builds the map of `points` (world frame, z up). The stages are in src/map/build_stages.hpp.
  /// @throws ParameterError for invalid parameters; CloudError for an empty cloud, no finite point, fewer
  /// than 3 points, collinear or identical points, or a cloud beyond `memory_limit_bytes`; whatever
  /// `progress` throws. `progress` (optional) is told how far the build is.
  /// Files: buildMapFromFile(), saveMap(), loadMap() and exportCostCloud() in surfel_nav/io/map_io.hpp.
  static SurfelMap build(const std::vector<Eigen::Vector3d>& points, const SurfelMapParams& params = {},
                         const BuildProgress& progress = {});
  /// @brief The same map from a cloud handed over (std::move, or a temporary such as loadCloud()'s): `points`
  /// is cleared, its memory released, as soon as the map's own grid holds its points, before the surfels are
  /// fitted, so that the cloud and the map are not both held at the build's peak (24 bytes a point less). A
  /// cloud rejected for what it holds (empty, no finite point, fewer than 3, collinear or identical, over
  /// `memory_limit_bytes`: all found before it is released) is left as it was; one whose build fails later (an
  /// elevated surfel beyond the local frame, too many surfel columns, a throwing `progress`, no memory) is
  /// cleared.
  static SurfelMap build(std::vector<Eigen::Vector3d>&& points, const SurfelMapParams& params = {},
                         const BuildProgress& progress = {});

  bool empty() const;
  std::size_t size() const;
  const std::vector<Surfel>& surfels() const;
  const Surfel& surfel(std::size_t i) const;
  const SurfelMapParams& params() const;
  const MapStats& stats() const;
  /// Local frame origin (world coordinates of local (0, 0, 0)).
  const Eigen::Vector3d& origin() const;
  /// Axis-aligned bounds of the elevated surfels, world frame.
  Eigen::AlignedBox3d bounds() const;

  /// @brief v_s + d_e n_s (eq. 7), world frame.
  Eigen::Vector3d elevatedPosition(std::size_t i) const;

  /// @brief The elevated surfel layer near `p`: among surfels whose elevated centre is within surfaceReach()
  /// of p horizontally, the one whose elevated plane passes closest to p vertically, if within
  /// `max_vertical_m`. Two surfaces over the same x, y (a deck and the road below) are never mixed: the one
  /// nearer p.z wins.
  SurfacePoint surfaceNear(const Eigen::Vector3d& p, double max_vertical_m) const;

  /// @brief Every separate surface layer over (x, y), sorted by height (one SurfacePoint per layer).
  std::vector<SurfacePoint> layersAt(double x, double y) const;
  /// @brief The same into `layers` (cleared first), reusing its storage: for a query per pixel of a picture.
  void layersAt(double x, double y, std::vector<SurfacePoint>& layers) const;

  /// @brief Snaps `p` to the nearest point of the elevated layer within `tolerance_m` (3-D distance), among
  /// the surfels for which `accept(index)` is true (e.g. Traversability::traversable for one robot; empty:
  /// every surfel). Empty result when nothing is that close. Traversability::snap: a robot's surfaces.
  SurfacePoint snap(const Eigen::Vector3d& p, double tolerance_m,
                    const std::function<bool(std::uint32_t)>& accept = {}) const;

  /// @brief Up to k surfels whose elevated centre is nearest to p within `max_radius_m`, nearest first.
  std::vector<std::uint32_t> nearestSurfels(const Eigen::Vector3d& p, std::size_t k, double max_radius_m) const;

  /// @brief The surfel whose occupancy volume holds p: horizontally within surfaceReach() of its elevated
  /// centre (the nearest such centre wins) and along its normal inside the waffle or cylinder.
  SurfacePoint occupant(const Eigen::Vector3d& p, VolumeModel model = VolumeModel::Cylinder) const;
  /// @brief Where a terrain-following motion passes over (x, y) of `line` (a point of its straight line), and
  /// who holds it: `on` = line with z on the layer surfaceNear(line, infinity) finds (line's z off the surface),
  /// and the result is occupant(on), the same bit for bit as those two calls, from one walk of the grid (the
  /// per-state work of a motion check).
  SurfacePoint occupantOnSurface(const Eigen::Vector3d& line, Eigen::Vector3d& on) const;

  /// @brief Per-surfel volume tests: offset of p along the normal from the elevated surfel, and p's distance
  /// from the normal axis within surfaceReach().
  bool inCylinder(std::size_t i, const Eigen::Vector3d& p) const;
  bool inWaffle(std::size_t i, const Eigen::Vector3d& p) const;

  /// @brief Number of original (preprocessed) cloud points the map keeps for body checks.
  std::size_t pointCount() const;
  /// @brief Whether any original cloud point lies inside the box of half extents `half` placed at `pose`
  /// (box frame -> world).
  bool anyPointInBox(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) const;

private:
  using Impl = detail::MapImpl;
  friend struct detail::MapAccess;  // the build stages and map_io.cpp
  explicit SurfelMap(std::shared_ptr<const Impl> impl);

  std::shared_ptr<const Impl> impl_;
};

}  // namespace surfel_nav
