// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include <omp.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>

#include "map/build_stages.hpp"
#include "map/large_buffer.hpp"
#include "map/surface_layers.hpp"
#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"

namespace surfel_nav {
namespace {

/// Sets the OpenMP team size of this thread's parallel regions for the lifetime of the scope.
class ThreadScope {
public:
  explicit ThreadScope(int n) : saved_(omp_get_max_threads()) {
    if (n > 0) omp_set_num_threads(n);
  }
  ~ThreadScope() { omp_set_num_threads(saved_); }

private:
  int saved_;
};

/// SurfelMap::build's stages; `release` (null: none) is cleared once the points are gridded.
std::shared_ptr<detail::MapImpl> buildMap(const std::vector<Eigen::Vector3d>& points, const SurfelMapParams& params,
                                          const BuildProgress& progress, std::vector<Eigen::Vector3d>* release) {
  const auto t0 = std::chrono::steady_clock::now();
  // Fractions at the start of each stage: rough shares of a 1 M-point build's time.
  constexpr double kGridStart = 0.05, kSampleStart = 0.2, kFitStart = 0.25, kFitEnd = 0.95;
  const auto report = [&](const char* phase, double fraction) {
    if (progress) progress(phase, fraction);
  };
  params.validate();
  if (points.empty()) throw CloudError("the cloud is empty: no point to build a map from");
  const ThreadScope threads(params.num_threads);

  report("preprocessing", 0.0);
  detail::PreparedCloud cloud = detail::preprocessCloud(points, params);
  auto impl = std::make_shared<detail::MapImpl>();
  impl->params = params;
  impl->origin = detail::localOrigin(cloud);
  impl->stats.points_in = points.size();
  impl->stats.points_used = cloud.used;

  report("gridding", kGridStart);
  detail::gridPoints(cloud, impl->origin, params, impl->points);
  if (release) std::vector<Eigen::Vector3d>().swap(*release);  // the grid holds what the build reads of it

  report("sampling", kSampleStart);
  std::vector<Eigen::Vector3f> centres =
      detail::sampleCentres(impl->points, static_cast<float>(params.sampling_voxel_m));

  impl->stats.z_quantum_m = detail::detectZQuantum(impl->points.zs(), impl->points.size());
  // A lattice coarser than the neighbourhood is no voxel grid but flat surfaces at exact heights (the floors of a
  // simulated building, 3 m apart): each neighbourhood holds one of them, and they stay separate surfaces.
  if (impl->stats.z_quantum_m > params.neighbor_radius_m) impl->stats.z_quantum_m = 0.0;
  detail::fitSurfels(impl->points, centres, impl->origin, params, impl->stats.z_quantum_m, impl->surfels,
                     progress ? std::function<void(double)>(
                                    [&](double f) { report("fitting", kFitStart + (kFitEnd - kFitStart) * f); })
                              : std::function<void(double)>());
  std::vector<Eigen::Vector3f>().swap(centres);  // released before finalize's buffers: a lower peak
  detail::judgeSurfels(impl->surfels, params);

  report("finalizing", kFitEnd);
  detail::finalize(*impl);
  impl->stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report("finalizing", 1.0);
  return impl;
}

}  // namespace

SurfelMap::SurfelMap() : impl_(std::make_shared<Impl>()) {}
SurfelMap::SurfelMap(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

SurfelMap SurfelMap::build(const std::vector<Eigen::Vector3d>& points, const SurfelMapParams& params,
                           const BuildProgress& progress) {
  return SurfelMap(buildMap(points, params, progress, nullptr));
}

SurfelMap SurfelMap::build(std::vector<Eigen::Vector3d>&& points, const SurfelMapParams& params,
                           const BuildProgress& progress) {
  return SurfelMap(buildMap(points, params, progress, &points));
}

namespace detail {

namespace {
/// n_z of a 45 deg tilt: steeper surfels (walls, steep faces) are no layer a robot could stand on.
constexpr float kStandableNormalZ = 0.7071f;
}  // namespace

void finalize(MapImpl& impl) {
  const SurfelMapParams& p = impl.params;
  impl.reach = static_cast<float>(p.surfaceReach());
  impl.half_thickness = static_cast<float>(0.5 * p.volume_thickness_m);
  impl.waffle_half =
      static_cast<float>((std::floor(0.5 * p.volume_thickness_m / p.waffle_step_m) + 0.5) * p.waffle_step_m);
  // Two layers over one x, y are at least a slab apart: the build separates surfaces at empty gaps wider than
  // layer_gap_m between their points, and their fitted planes are that far apart plus the points' spread.
  impl.layer_gap = static_cast<float>(1.5 * (p.layer_gap_m + impl.stats.z_quantum_m));
  const std::size_t n = impl.surfels.size();
  MapStats& st = impl.stats;
  st.surfels = n;
  st.traversable = 0;
  st.too_few_points = 0;
  // Elevated centres (eq. 7) are computed where they are needed, never stored in surfel order: the map keeps
  // them once, in the query records.
  const float de = static_cast<float>(p.elevation_m);
  const auto elevated = [&](std::size_t i) {
    const Surfel& s = impl.surfels[i];
    return Eigen::Vector3f(impl.toLocal(s.center) + de * s.normal);
  };
  const std::int64_t count = static_cast<std::int64_t>(n);
  std::int64_t beyond = count;  // the first surfel outside the local frame
  std::size_t traversable = 0, too_few = 0;
#pragma omp parallel for schedule(static) reduction(min : beyond) reduction(+ : traversable, too_few)
  for (std::int64_t i = 0; i < count; ++i) {
    const Surfel& s = impl.surfels[i];
    if (!(elevated(i).cwiseAbs().maxCoeff() <= 2.0 * kMaxLocalExtent)) beyond = std::min(beyond, i);
    if (s.traversable()) ++traversable;
    if (s.failed & kTooFewPoints) ++too_few;
  }
  if (beyond < count) {
    std::ostringstream m;
    m << "elevated surfel " << beyond << " lies " << elevated(beyond).cwiseAbs().maxCoeff()
      << " m from the map's origin, beyond the " << 2.0 * kMaxLocalExtent << " m of its local frame (elevation_m "
      << p.elevation_m << ")";
    throw CloudError(m.str());
  }
  st.traversable = traversable;
  st.too_few_points = too_few;
  impl.surfel_grid.build(n, elevated, impl.reach, maxColumns(n), /*keep_ids=*/true, /*keep_xy=*/false);
  reserveLarge(impl.slots, n);
  impl.slots.resize(n);
  reserveLarge(impl.slot_of, n);
  impl.slot_of.resize(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t s = 0; s < count; ++s) {
    const std::uint32_t i = impl.surfel_grid.id(static_cast<std::uint32_t>(s));
    impl.slots[s] = {elevated(i), impl.surfels[i].normal, i};
    impl.slot_of[i] = static_cast<std::uint32_t>(s);
  }
  impl.surfel_grid.releaseIds();  // the records hold them
  std::size_t layers_max = n > 0 ? 1 : 0;
  const detail::ColumnGrid& g = impl.surfel_grid;
  const std::int64_t columns = static_cast<std::int64_t>(g.columns());
#pragma omp parallel for schedule(static) reduction(max : layers_max)
  for (std::int64_t c = 0; c < columns; ++c) {
    std::size_t layers = 0;
    float last = -std::numeric_limits<float>::infinity();
    for (std::uint32_t s = g.columnBegin(c); s < g.columnEnd(c); ++s) {
      // Layers are surfaces a robot could stand on: walls and steep faces (tilt > 45 deg) do not count.
      if (impl.slots[s].normal.z() < kStandableNormalZ) continue;
      if (g.zs()[s] - last > impl.layer_gap) ++layers;
      last = g.zs()[s];
    }
    layers_max = std::max(layers_max, layers);
  }
  st.max_layers = layers_max;
}

}  // namespace detail

bool SurfelMap::empty() const { return impl_->surfels.empty(); }
std::size_t SurfelMap::size() const { return impl_->surfels.size(); }
const std::vector<Surfel>& SurfelMap::surfels() const { return impl_->surfels; }
const Surfel& SurfelMap::surfel(std::size_t i) const { return impl_->surfels.at(i); }
const SurfelMapParams& SurfelMap::params() const { return impl_->params; }
const MapStats& SurfelMap::stats() const { return impl_->stats; }
const Eigen::Vector3d& SurfelMap::origin() const { return impl_->origin; }
std::size_t SurfelMap::pointCount() const { return impl_->points.size(); }

Eigen::Vector3d SurfelMap::elevatedPosition(std::size_t i) const {
  return impl_->toWorld(impl_->slots[impl_->slot_of.at(i)].centre);
}

Eigen::AlignedBox3d SurfelMap::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& r : impl_->slots) box.extend(impl_->toWorld(r.centre));
  return box;
}

}  // namespace surfel_nav
