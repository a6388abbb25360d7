// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <sstream>

#include "map/large_buffer.hpp"
#include "map/plane_fit.hpp"
#include "map/surface_layers.hpp"
#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/cost_critics.hpp"

namespace surfel_nav {
namespace {

void requirePositive(const char* name, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream m;
    m << "parameter '" << name << "' must be finite and > 0, got " << v;
    throw ParameterError(m.str());
  }
}

void requireNonNegative(const char* name, double v) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream m;
    m << "parameter '" << name << "' must be finite and >= 0, got " << v;
    throw ParameterError(m.str());
  }
}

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

/// Rough peak memory of a build of n points, for the up-front limit check.
std::size_t estimateBuildBytes(std::size_t n, const Eigen::Vector3d& extent, const SurfelMapParams& p) {
  // Dense grids: the point grid (columns of d_s) and the surfel grid (columns of surfaceReach()).
  const auto columns = [&](double cell) { return (extent.x() / cell + 2) * (extent.y() / cell + 2); };
  const double bytes = static_cast<double>(n) * 140.0 + (columns(p.sampling_voxel_m) + columns(p.surfaceReach())) * 4.0;
  // Saturate in double: a tiny voxel can make the column count infinite.
  constexpr double kMax = static_cast<double>(std::numeric_limits<std::size_t>::max() / 2);
  return bytes < kMax ? static_cast<std::size_t>(bytes) : static_cast<std::size_t>(kMax);
}

/// Refuses identical or collinear clouds: no surfel plane could be fitted anywhere.
template <class Get>
void checkNotDegenerate(std::size_t n, Get& get) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += get(i).template cast<double>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d q = get(i).template cast<double>() - mean;
    cov.noalias() += q * q.transpose();
  }
  cov /= static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues();
  constexpr double kTiny = 1e-5 * 1e-5;  // (10 micrometres)^2
  if (ev(2) <= kTiny) throw CloudError("all points of the cloud are identical: no surface to build a map of");
  if (ev(1) <= kTiny)
    throw CloudError("all points of the cloud are collinear: no plane can be fitted to a line of points");
}

/// Lengths beyond the largest map extent (100 km) are refused: in the float local frame they would become
/// infinite cells and NaN column indices.
void requireAtMostMapExtent(const char* name, double v) {
  if (v > detail::kMaxLocalExtent) {
    std::ostringstream m;
    m << "parameter '" << name << "' must be <= " << detail::kMaxLocalExtent << " m (the largest map extent), got " << v;
    throw ParameterError(m.str());
  }
}

}  // namespace

void SurfelMapParams::validate() const {
  requirePositive("sampling_voxel_m (d_s)", sampling_voxel_m);
  requirePositive("neighbor_radius_m (r_s)", neighbor_radius_m);
  // Below a millimetre the float local frame (about 8 mm resolution 100 km from its origin) cannot hold
  // the voxel, and the z voxel index of a 100 km tall cloud would not fit an int.
  if (sampling_voxel_m < kMinSamplingVoxel) {
    std::ostringstream m;
    m << "parameter 'sampling_voxel_m (d_s)' must be >= " << kMinSamplingVoxel << " m, got " << sampling_voxel_m;
    throw ParameterError(m.str());
  }
  if (!std::isfinite(disc_radius_m)) throw ParameterError("parameter 'disc_radius_m' must be finite");
  if (!std::isfinite(surface_reach_m)) throw ParameterError("parameter 'surface_reach_m' must be finite");
  requireNonNegative("elevation_m (d_e)", elevation_m);
  requirePositive("waffle_step_m (s_size)", waffle_step_m);
  requirePositive("volume_thickness_m", volume_thickness_m);
  requirePositive("ransac_threshold_m", ransac_threshold_m);
  requirePositive("layer_gap_m", layer_gap_m);
  requireNonNegative("min_headroom_m", min_headroom_m);
  if (static_cast<std::uint8_t>(height_diff) > static_cast<std::uint8_t>(HeightDiff::ZRange))
    throw ParameterError("parameter 'height_diff' is not a HeightDiff value");
  if (ransac_max_iterations < 1)
    throw ParameterError("parameter 'ransac_max_iterations' must be >= 1, got " + std::to_string(ransac_max_iterations));
  if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0))
    throw ParameterError("parameter 'ransac_confidence' must be in (0, 1), got " + std::to_string(ransac_confidence));
  if (min_neighbors < 3)
    throw ParameterError("parameter 'min_neighbors' must be >= 3 (a plane needs 3 points), got " +
                         std::to_string(min_neighbors));
  if (num_threads < 0) throw ParameterError("parameter 'num_threads' must be >= 0, got " + std::to_string(num_threads));
  requireNonNegative("preprocess.voxel_leaf_m", preprocess.voxel_leaf_m);
  if (preprocess.sor_k < 0) throw ParameterError("parameter 'preprocess.sor_k' must be >= 0");
  if (preprocess.sor_k > 0) requirePositive("preprocess.sor_stddev", preprocess.sor_stddev);
  for (const auto& [name, v] : {std::pair<const char*, double>{"sampling_voxel_m (d_s)", sampling_voxel_m},
                                {"neighbor_radius_m (r_s)", neighbor_radius_m},
                                {"disc_radius_m", disc_radius_m},
                                {"surface_reach_m", surface_reach_m},
                                {"elevation_m (d_e)", elevation_m},
                                {"waffle_step_m (s_size)", waffle_step_m},
                                {"volume_thickness_m", volume_thickness_m},
                                {"ransac_threshold_m", ransac_threshold_m},
                                {"layer_gap_m", layer_gap_m},
                                {"min_headroom_m", min_headroom_m},
                                {"preprocess.voxel_leaf_m", preprocess.voxel_leaf_m}})
    requireAtMostMapExtent(name, v);
  CostCritics{critics};  // validates ranges and weights
}

SurfelMap::SurfelMap() : impl_(std::make_shared<Impl>()) {}
SurfelMap::SurfelMap(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

SurfelMap SurfelMap::build(const std::vector<Eigen::Vector3d>& points, const SurfelMapParams& params,
                           const BuildProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  // Fractions at the start of each phase: rough shares of a 1 M-point build's time.
  const auto report = [&](const char* phase, double fraction) {
    if (progress) progress(phase, fraction);
  };
  params.validate();
  const CostCritics critics(params.critics);
  if (points.empty()) throw CloudError("the cloud is empty: no point to build a map from");
  const ThreadScope threads(params.num_threads);

  // Local frame (float) relative to the floor of the minimum corner. Without voxel / outlier filtering the
  // input is converted in one pass, skipping non-finite points, with no double-precision copy.
  std::size_t finite = 0;
  std::vector<Eigen::Vector3d> filtered;
  const bool filtering = params.preprocess.voxel_leaf_m > 0.0 || params.preprocess.sor_k > 0;
  report("preprocessing", 0.0);
  if (filtering) filtered = detail::preprocess(points, params.preprocess, &finite);
  const std::vector<Eigen::Vector3d>& src = filtering ? filtered : points;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::size_t used = 0;
  for (const auto& p : src)
    if (p.allFinite()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      ++used;
    }
  if (!filtering) finite = used;
  if (finite == 0)
    throw CloudError("all " + std::to_string(points.size()) + " points of the cloud are NaN or Inf");
  if (used < 3)
    throw CloudError("the cloud has " + std::to_string(used) + " finite point(s) after preprocessing; a plane needs at least 3");
  constexpr double kMaxExtent = detail::kMaxLocalExtent;
  if (!((hi - lo).maxCoeff() <= kMaxExtent)) {
    std::ostringstream m;
    m << "the cloud spans " << (hi - lo).maxCoeff() << " m (x " << lo.x() << " .. " << hi.x() << ", y " << lo.y()
      << " .. " << hi.y() << ", z " << lo.z() << " .. " << hi.z() << "), more than the " << kMaxExtent
      << " m a map may span: crop it or remove far outliers (preprocess.sor_k)";
    throw CloudError(m.str());
  }
  if (params.memory_limit_bytes > 0) {
    const std::size_t need = estimateBuildBytes(used, hi - lo, params);
    if (need > params.memory_limit_bytes) {
      std::ostringstream m;
      m << "building a map of " << used << " points would need about " << (need >> 20) << " MiB, over the limit of "
        << (params.memory_limit_bytes >> 20) << " MiB (memory_limit_bytes)";
      throw CloudError(m.str());
    }
  }

  auto impl = std::make_shared<Impl>();
  impl->params = params;
  impl->origin = lo.array().floor().matrix();
  // The grid reads the cloud in place, converted to the local frame on the fly (no copy of the cloud).
  std::vector<std::uint32_t> finite_index;  // only when some points are not finite
  if (used != src.size()) {
    finite_index.reserve(used);
    for (std::size_t i = 0; i < src.size(); ++i)
      if (src[i].allFinite()) finite_index.push_back(static_cast<std::uint32_t>(i));
  }
  const Eigen::Vector3d origin = impl->origin;
  const auto local = [&](std::size_t i) -> Eigen::Vector3f {
    return ((finite_index.empty() ? src[i] : src[finite_index[i]]) - origin).cast<float>();
  };
  checkNotDegenerate(used, local);
  report("gridding", 0.05);

  const float ds = static_cast<float>(params.sampling_voxel_m);
  const float rs = static_cast<float>(params.neighbor_radius_m);
  impl->points.build(used, local, detail::pointColumnSize(params), detail::maxColumns(used), /*keep_ids=*/false);
  std::vector<Eigen::Vector3d>().swap(filtered);
  std::vector<std::uint32_t>().swap(finite_index);

  // Uniform sampling (d_s voxels): in each voxel the point nearest the voxel centre is a surfel centre.
  report("sampling", 0.2);
  std::vector<Eigen::Vector3f> centres;
  {
    const detail::ColumnGrid& sampling = impl->points;  // columns of d_s: voxel runs are contiguous in z
    const float* zs = sampling.zs();
    const auto voxelOf = [&](std::uint32_t s) { return static_cast<int>(std::floor(zs[s] / ds)); };
    // Calls f(column, iz, begin, end) for each voxel of the columns [c0, c1): a run of slots of one column
    // with the same z index.
    const auto forEachVoxel = [&](std::size_t c0, std::size_t c1, auto&& f) {
      for (std::size_t c = c0; c < c1; ++c)
        for (std::uint32_t s = sampling.columnBegin(c), e = sampling.columnEnd(c); s < e;) {
          const std::uint32_t b = s;
          const int iz = voxelOf(s);
          while (s < e && voxelOf(s) == iz) ++s;
          f(c, iz, b, s);
        }
    };
    // In a fixed number of column ranges (the same centres in the same order for any thread count): counted
    // first, so that the centres and the surfels are allocated (and prepared) once, at their size, then each
    // range writes its own.
    constexpr std::int64_t kRanges = 256;
    const std::size_t ncols = sampling.columns();
    const auto rangeBegin = [&](std::int64_t k) { return ncols * static_cast<std::size_t>(k) / kRanges; };
    std::vector<std::size_t> first(kRanges + 1, 0);
#pragma omp parallel for schedule(dynamic, 8)
    for (std::int64_t k = 0; k < kRanges; ++k) {
      std::size_t voxels = 0;
      forEachVoxel(rangeBegin(k), rangeBegin(k + 1), [&](std::size_t, int, std::uint32_t, std::uint32_t) { ++voxels; });
      first[k + 1] = voxels;
    }
    for (std::int64_t k = 0; k < kRanges; ++k) first[k + 1] += first[k];
    const std::size_t voxels = first[kRanges];
    detail::reserveLarge(centres, voxels);
    centres.resize(voxels);  // Eigen vectors: no initialisation
    detail::reserveLarge(impl->surfels, voxels);
#pragma omp parallel for schedule(dynamic, 8)
    for (std::int64_t k = 0; k < kRanges; ++k) {
      std::size_t out = first[k];
      forEachVoxel(rangeBegin(k), rangeBegin(k + 1), [&](std::size_t c, int iz, std::uint32_t b, std::uint32_t e) {
        const Eigen::Vector3f centre((static_cast<float>(c % sampling.nx()) + 0.5f) * ds,
                                     (static_cast<float>(c / sampling.nx()) + 0.5f) * ds,
                                     (static_cast<float>(iz) + 0.5f) * ds);
        std::uint32_t best = b;
        float best_d = std::numeric_limits<float>::infinity();
        for (std::uint32_t s = b; s < e; ++s) {
          const float d = (sampling.point(s) - centre).squaredNorm();
          if (d < best_d) {  // slots are in (z, index) order: ties keep the first, deterministically
            best_d = d;
            best = s;
          }
        }
        centres[out++] = sampling.point(best);
      });
    }
  }

  // Surfels: plane fit on the r_s-neighbourhood from the original cloud, then the critics (eqs. 1-6), on the
  // points of the surfel's own surface only (surface_layers.hpp), and the headroom above it.
  impl->surfels.resize(centres.size());
  const float r2 = rs * rs;
  const std::int64_t m = static_cast<std::int64_t>(centres.size());
  // A cloud stored on a height grid has terraces of one height step q. When q is coarser than the RANSAC band
  // (0.75 q > ransac_threshold_m), RANSAC fits one terrace's flat top; least squares over the staircase follows
  // the ramp it steps along.
  impl->stats.z_quantum_m = detail::detectZQuantum(impl->points.zs(), impl->points.size());
  const float z_quantum = static_cast<float>(impl->stats.z_quantum_m);
  const bool ransac = params.plane_fit == PlaneFit::Ransac && 0.75 * impl->stats.z_quantum_m <= params.ransac_threshold_m;
  // On a height grid, one step q between neighbouring points is the grid's: surfaces are a wider gap apart.
  const float gap = static_cast<float>(params.layer_gap_m + impl->stats.z_quantum_m);
  const float inlier_band =
      ransac ? static_cast<float>(params.ransac_threshold_m) : std::numeric_limits<float>::infinity();
  const float headroom_search = static_cast<float>(params.headroomSearch());
  // "Directly above" a surfel: within 1.5 d_s, so that a voxelised ceiling (one point per d_s cell) has points
  // round the centre in every quadrant.
  const float headroom_radius = 1.5f * ds;
  // Only near a point-grid column with an empty vertical gap inside can a surfel have a ceiling: 3/4 of the
  // gap, and at least what the thinnest deck keeps (a 0.15 m slab on a 12 % ramp leaves 0.15 - 0.12 x the
  // column's diagonal empty between its faces within one column: 0.116 m at d_s = 0.2 m). Ground of up to
  // 45 deg sampled every 0.1 m leaves less between its points.
  constexpr float kThinnestDeckM = 0.15f, kSteepestDeckGradient = 0.12f;
  const float deck_gap = kThinnestDeckM - kSteepestDeckGradient * std::sqrt(2.f) * detail::pointColumnSize(params);
  const detail::ColumnGrid& grid = impl->points;
  const detail::GappedColumns gapped(grid, std::max(0.75f * gap, deck_gap), headroom_radius);
  // On a lattice fitted by least squares, the plane is taken over 9 steps (fitOnLattice: 1.8 m at q = 0.2 m).
  constexpr float kLatticeFitSteps = 9.f;
  const float lattice_radius = !ransac && z_quantum > 0.f ? std::max(rs, kLatticeFitSteps * z_quantum) : 0.f;
  const auto fit = [&](const detail::Neighborhood& nb, std::int64_t i, std::vector<float>& scratch) {
    return ransac ? detail::fitPlaneRansac(nb, params, static_cast<std::uint64_t>(i), scratch) : detail::fitPlanePca(nb);
  };
  // In slices, with progress reported between them (outside any parallel region, so that an exception
  // thrown by the callback cannot cross OpenMP). Each surfel depends on its index only: same map.
  constexpr double kFitStart = 0.25, kFitEnd = 0.95;
  constexpr std::int64_t kSlices = 50;
  const std::int64_t slice =
      progress ? std::max<std::int64_t>(4096, (m + kSlices - 1) / kSlices) : std::max<std::int64_t>(m, 1);
  for (std::int64_t lo_i = 0; lo_i < m; lo_i += slice) {
    const std::int64_t hi_i = std::min(m, lo_i + slice);
    report("fitting", kFitStart + (kFitEnd - kFitStart) * static_cast<double>(lo_i) / static_cast<double>(m));
#pragma omp parallel
    {
      detail::Neighborhood nb;
      std::vector<float> scratch;
      detail::LayerScratch layers;
      const float *px = impl->points.xs(), *py = impl->points.ys(), *pz = impl->points.zs();
#pragma omp for schedule(dynamic, 512)
      for (std::int64_t i = lo_i; i < hi_i; ++i) {
        const Eigen::Vector3f& c = centres[i];
        nb.clear();
        // Surfel-local coordinates keep float precision; nb holds the point-grid columns one after the other.
        impl->points.forEachRange(c.x(), c.y(), rs, c.z() - rs, c.z() + rs, [&](std::uint32_t b, std::uint32_t e) {
          nb.beginColumn();
          nb.appendWithin(px, py, pz, b, e, c.x(), c.y(), c.z(), r2);
        });
        Surfel& s = impl->surfels[i];
        s.center = c.cast<double>() + impl->origin;
        s.headroom_m = headroom_search;
        const auto enough = [&] { return nb.size() >= static_cast<std::size_t>(params.min_neighbors); };
        detail::Plane plane;
        if (enough()) plane = fit(nb, i, scratch);
        // Other surfaces under this one leave the neighbourhood (only a point more than a gap below the centre
        // can be one, which the critics' pass tells); the plane is fitted again if they shaped it (RANSAC: some
        // were inliers; least squares: always), twice at most: the second fit can reveal a column the first
        // mixed up.
        CriticValues v;
        for (int pass = 0; plane.ok; ++pass) {
          float lowest = 0.f;
          v = CostCritics::measure(plane.normal, plane.d, nb.x.data(), nb.y.data(), nb.z.data(), nb.size(),
                                   params.height_diff, z_quantum, &lowest);
          if (pass == 2 || !(lowest - plane.d < -gap)) break;
          const detail::LayerDrop drop = detail::dropLowerLayers(nb, plane, gap, inlier_band, layers);
          if (drop.dropped == 0) break;
          if (drop.dropped_inliers > 0) plane = enough() ? fit(nb, i, scratch) : detail::Plane{};
        }
        Eigen::Vector3f centre = c;
        if (plane.ok && lattice_radius > rs) {
          plane = detail::fitOnLattice(grid, c, plane, lattice_radius, z_quantum, gap, layers);
          v = CostCritics::measure(plane.normal, plane.d, nb.x.data(), nb.y.data(), nb.z.data(), nb.size(),
                                   params.height_diff, z_quantum);
          // The sampled point's height is the lattice's, up to q/2 off the surface: the surfel's centre is the
          // plane's point under it, so that neighbouring surfels on a ramp meet instead of stepping by q.
          centre = c - plane.d * plane.normal;
          s.center = centre.cast<double>() + impl->origin;
        }
        s.num_neighbors = static_cast<std::uint32_t>(nb.size());
        if (!plane.ok) {
          s.failed = kTooFewPoints;
          s.cost = static_cast<float>(params.critics.max_cost);
          continue;
        }
        s.normal = plane.normal;
        s.tilt_deg = static_cast<float>(v.tilt_deg);
        s.roughness_m = static_cast<float>(v.roughness_m);
        s.height_diff_m = static_cast<float>(v.height_diff_m);
        s.clearance_m = static_cast<float>(v.clearance_m);
        if (gapped.near(centre.x(), centre.y()))
          s.headroom_m =
              detail::measureHeadroom(grid, centre, plane.normal, headroom_radius, gap, headroom_search, layers);
        s.failed = static_cast<std::uint8_t>(critics.failedCritics(v) | headroomFlag(s.headroom_m, params.min_headroom_m));
        s.cost = s.failed ? static_cast<float>(params.critics.max_cost) : static_cast<float>(critics.cost(v));
      }
    }
  }

  impl->stats.points_in = points.size();
  impl->stats.points_used = used;
  report("finalizing", kFitEnd);
  detail::finalize(*impl);
  impl->stats.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report("finalizing", 1.0);
  return SurfelMap(std::move(impl));
}

namespace detail {

void finalize(SurfelMap::Impl& impl) {
  const SurfelMapParams& p = impl.params;
  impl.reach = static_cast<float>(p.surfaceReach());
  impl.half_thickness = static_cast<float>(0.5 * p.volume_thickness_m);
  impl.waffle_half =
      static_cast<float>((std::floor(0.5 * p.volume_thickness_m / p.waffle_step_m) + 0.5) * p.waffle_step_m);
  // Two layers over one x, y are at least a slab apart: the build separates surfaces at empty gaps wider than
  // layer_gap_m between their points, and their fitted planes are that far apart plus the points' spread.
  impl.layer_gap = static_cast<float>(1.5 * (p.layer_gap_m + impl.stats.z_quantum_m));
  const std::size_t n = impl.surfels.size();
  reserveLarge(impl.elevated, n);
  impl.elevated.resize(n);
  impl.traversable.clear();
  MapStats& st = impl.stats;
  st.surfels = n;
  st.traversable = 0;
  st.too_few_points = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Surfel& s = impl.surfels[i];
    impl.elevated[i] = impl.toLocal(s.center) + static_cast<float>(p.elevation_m) * s.normal;  // eq. 7
    if (!(impl.elevated[i].cwiseAbs().maxCoeff() <= 2.0 * kMaxLocalExtent)) {
      std::ostringstream m;
      m << "elevated surfel " << i << " lies " << impl.elevated[i].cwiseAbs().maxCoeff()
        << " m from the map's origin, beyond the " << 2.0 * kMaxLocalExtent << " m of its local frame (elevation_m "
        << p.elevation_m << ")";
      throw CloudError(m.str());
    }
    if (s.traversable()) impl.traversable.push_back(static_cast<std::uint32_t>(i));
    if (s.failed & kTooFewPoints) ++st.too_few_points;
  }
  st.traversable = impl.traversable.size();
  impl.surfel_grid.build(impl.elevated, impl.reach, maxColumns(n));
  std::size_t layers_max = n > 0 ? 1 : 0;
  const detail::ColumnGrid& g = impl.surfel_grid;
  for (std::size_t c = 0; c < g.columns(); ++c) {
    std::size_t layers = 0;
    float last = -std::numeric_limits<float>::infinity();
    for (std::uint32_t s = g.columnBegin(c); s < g.columnEnd(c); ++s) {
      // Layers are surfaces a robot could stand on: walls and steep faces (tilt > 45 deg) do not count.
      if (impl.surfels[g.id(s)].normal.z() < 0.7071f) continue;
      if (g.point(s).z() - last > impl.layer_gap) ++layers;
      last = g.point(s).z();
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
const std::vector<std::uint32_t>& SurfelMap::traversableIndices() const { return impl_->traversable; }
const SurfelMapParams& SurfelMap::params() const { return impl_->params; }
const MapStats& SurfelMap::stats() const { return impl_->stats; }
const Eigen::Vector3d& SurfelMap::origin() const { return impl_->origin; }
std::size_t SurfelMap::pointCount() const { return impl_->points.size(); }

Eigen::Vector3d SurfelMap::elevatedPosition(std::size_t i) const { return impl_->toWorld(impl_->elevated.at(i)); }

Eigen::AlignedBox3d SurfelMap::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& e : impl_->elevated) box.extend(impl_->toWorld(e));
  return box;
}

}  // namespace surfel_nav
