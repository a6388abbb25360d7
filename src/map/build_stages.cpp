// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/build_stages.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "map/large_buffer.hpp"
#include "map/plane_fit.hpp"
#include "map/surface_layers.hpp"
#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"

namespace surfel_nav::detail {
namespace {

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
  // Sums over a fixed number of chunks, added in chunk order: the same verdict for any thread count.
  constexpr std::int64_t kChunks = 16;
  const auto chunkBegin = [n](std::int64_t k) { return n * static_cast<std::size_t>(k) / kChunks; };
  Eigen::Vector3d sums[kChunks];
  Eigen::Matrix3d squares[kChunks];
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < kChunks; ++k) {
    sums[k].setZero();
    for (std::size_t i = chunkBegin(k); i < chunkBegin(k + 1); ++i) sums[k] += get(i).template cast<double>();
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& s : sums) mean += s;
  mean /= static_cast<double>(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < kChunks; ++k) {
    squares[k].setZero();
    for (std::size_t i = chunkBegin(k); i < chunkBegin(k + 1); ++i) {
      const Eigen::Vector3d q = get(i).template cast<double>() - mean;
      squares[k].noalias() += q * q.transpose();
    }
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Matrix3d& m : squares) cov += m;
  cov /= static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues();
  constexpr double kTiny = 1e-5 * 1e-5;  // (10 micrometres)^2
  if (ev(2) <= kTiny) throw CloudError("all points of the cloud are identical: no surface to build a map of");
  if (ev(1) <= kTiny)
    throw CloudError("all points of the cloud are collinear: no plane can be fitted to a line of points");
}

// Constants of the fit stage, named.
/// A voxelised ceiling has one point per d_s cell: "directly above" a surfel is within this many d_s, so that
/// it has points round the centre in every quadrant.
constexpr float kHeadroomRadiusVoxels = 1.5f;
/// The thinnest deck and the steepest deck gradient the gapped-column mask must see (a car-park slab on its
/// ramp): such a slab keeps kThinnestDeckM - kSteepestDeckGradient x the column's diagonal empty between its
/// faces within one column.
constexpr float kThinnestDeckM = 0.15f, kSteepestDeckGradient = 0.12f;
/// A column counts as gapped from this fraction of the layer gap on.
constexpr float kGappedColumnFraction = 0.75f;
/// RANSAC's inlier band must hold the lattice's rounding: 0.75 q, else least squares follows the staircase.
constexpr double kRansacLatticeFraction = 0.75;
/// On a lattice fitted by least squares, the plane is taken over this many steps (fitOnLattice: 1.8 m at
/// q = 0.2 m).
constexpr float kLatticeFitSteps = 9.f;
/// Passes of the layer rule: the plane is fitted again at most this many times after dropping lower layers.
constexpr int kMaxLayerRefits = 2;

/// nb := the points of `grid` within r of c (local frame), relative to c, one point-grid column after the other
/// (forEachRange's columns, in its order), with room made once per run of columns.
void gatherNeighborhood(const ColumnGrid& grid, const Eigen::Vector3f& c, float r, Neighborhood& nb) {
  nb.clear();
  const float *px = grid.xs(), *py = grid.ys(), *pz = grid.zs();
  const float zlo = c.z() - r, zhi = c.z() + r, r2 = r * r;
  grid.forEachColumnRun(c.x(), c.y(), r, [&](const std::uint32_t* starts, int count) {
    nb.ensure(starts[count] - starts[0], static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) {
      std::uint32_t b = starts[k], e = starts[k + 1];
      grid.cutToWindow(b, e, zlo, zhi);
      if (b == e) continue;
      nb.beginColumn();
      nb.appendWithin(px, py, pz, b, e, c.x(), c.y(), c.z(), r2);
    }
  });
}

}  // namespace

PreparedCloud preprocessCloud(const std::vector<Eigen::Vector3d>& points, const SurfelMapParams& params) {
  PreparedCloud cloud;
  // Without voxel / outlier filtering the input is read in place, skipping non-finite points, with no
  // double-precision copy.
  std::size_t finite = 0;
  const bool filtering = params.preprocess.voxel_leaf_m > 0.0 || params.preprocess.sor_k > 0;
  if (filtering) cloud.filtered = detail::preprocess(points, params.preprocess, &finite);
  const std::vector<Eigen::Vector3d>& src = filtering ? cloud.filtered : points;
  cloud.points = &src;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::size_t used = 0;
  for (const auto& p : src)
    if (p.allFinite()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      ++used;
    }
  if (!filtering) finite = used;
  if (finite == 0) throw CloudError("all " + std::to_string(points.size()) + " points of the cloud are NaN or Inf");
  if (used < 3)
    throw CloudError("the cloud has " + std::to_string(used) +
                     " finite point(s) after preprocessing; a plane needs at least 3");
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
  if (used != src.size()) {
    cloud.finite_index.reserve(used);
    for (std::size_t i = 0; i < src.size(); ++i)
      if (src[i].allFinite()) cloud.finite_index.push_back(static_cast<std::uint32_t>(i));
  }
  cloud.used = used;
  cloud.lo = lo;
  cloud.hi = hi;
  return cloud;
}

Eigen::Vector3d localOrigin(const PreparedCloud& cloud) { return cloud.lo.array().floor().matrix(); }

void gridPoints(PreparedCloud& cloud, const Eigen::Vector3d& origin, const SurfelMapParams& params, ColumnGrid& grid) {
  // The grid reads the cloud in place, converted to the local frame on the fly (no copy of the cloud).
  const auto local = [&](std::size_t i) -> Eigen::Vector3f { return (cloud.finitePoint(i) - origin).cast<float>(); };
  checkNotDegenerate(cloud.used, local);
  grid.build(cloud.used, local, detail::pointColumnSize(params), detail::maxColumns(cloud.used), /*keep_ids=*/false);
  std::vector<Eigen::Vector3d>().swap(cloud.filtered);
  std::vector<std::uint32_t>().swap(cloud.finite_index);
  cloud.points = nullptr;
}

std::vector<Eigen::Vector3f> sampleCentres(const ColumnGrid& sampling, float ds) {
  std::vector<Eigen::Vector3f> centres;
  const float* zs = sampling.zs();  // columns of d_s: voxel runs are contiguous in z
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
  // first, so that the centres are allocated (and prepared) once, at their size, then each range writes its
  // own.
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
  return centres;
}

void fitSurfels(const ColumnGrid& grid, const std::vector<Eigen::Vector3f>& centres, const Eigen::Vector3d& origin,
                const SurfelMapParams& params, double z_quantum_m, std::vector<Surfel>& surfels,
                const std::function<void(double)>& progress) {
  // Plane fit on the r_s-neighbourhood from the original cloud, then the critics (eqs. 2-5), on the points
  // of the surfel's own surface only (surface_layers.hpp), and the headroom above it.
  detail::reserveLarge(surfels, centres.size());
  surfels.resize(centres.size());
  const float ds = static_cast<float>(params.sampling_voxel_m);
  const float rs = static_cast<float>(params.neighbor_radius_m);
  const std::int64_t m = static_cast<std::int64_t>(centres.size());
  const float z_quantum = static_cast<float>(z_quantum_m);
  // A cloud stored on a height grid has terraces of one height step q. When q is coarser than the RANSAC band
  // (0.75 q > ransac_threshold_m), RANSAC fits one terrace's flat top; least squares over the staircase follows
  // the ramp it steps along.
  const bool ransac =
      params.plane_fit == PlaneFit::Ransac && kRansacLatticeFraction * z_quantum_m <= params.ransac_threshold_m;
  // On a height grid, one step q between neighbouring points is the grid's: surfaces are a wider gap apart.
  const float gap = static_cast<float>(params.layer_gap_m + z_quantum_m);
  const float inlier_band =
      ransac ? static_cast<float>(params.ransac_threshold_m) : std::numeric_limits<float>::infinity();
  const float headroom_search = static_cast<float>(params.headroomSearch());
  const float headroom_radius = kHeadroomRadiusVoxels * ds;
  // Only near a point-grid column with an empty vertical gap inside can a surfel have a ceiling: 3/4 of the
  // gap, and at least what the thinnest deck keeps (0.116 m at d_s = 0.2 m). Ground of up to 45 deg sampled
  // every 0.1 m leaves less between its points.
  const float deck_gap = kThinnestDeckM - kSteepestDeckGradient * std::sqrt(2.f) * detail::pointColumnSize(params);
  const detail::GappedColumns gapped(grid, std::max(kGappedColumnFraction * gap, deck_gap), headroom_radius);
  const float lattice_radius = !ransac && z_quantum > 0.f ? std::max(rs, kLatticeFitSteps * z_quantum) : 0.f;
  const auto fit = [&](detail::Neighborhood& nb, std::int64_t i, std::vector<float>& scratch) {
    return ransac ? detail::fitPlaneRansac(nb, params, static_cast<std::uint64_t>(i), scratch)
                  : detail::fitPlanePca(nb);
  };
  // In slices, with progress reported between them (outside any parallel region, so that an exception
  // thrown by the callback cannot cross OpenMP). Each surfel depends on its index only: same map.
  constexpr std::int64_t kSlices = 50;
  const std::int64_t slice =
      progress ? std::max<std::int64_t>(4096, (m + kSlices - 1) / kSlices) : std::max<std::int64_t>(m, 1);
  for (std::int64_t lo_i = 0; lo_i < m; lo_i += slice) {
    const std::int64_t hi_i = std::min(m, lo_i + slice);
    if (progress) progress(static_cast<double>(lo_i) / static_cast<double>(m));
#pragma omp parallel
    {
      detail::Neighborhood nb;
      std::vector<float> scratch;
      detail::LayerScratch layers;
#pragma omp for schedule(dynamic, 512)
      for (std::int64_t i = lo_i; i < hi_i; ++i) {
        const Eigen::Vector3f& c = centres[i];
        // Surfel-local coordinates keep float precision; nb holds the point-grid columns one after the other.
        gatherNeighborhood(grid, c, rs, nb);
        Surfel& s = surfels[i];
        s.center = c.cast<double>() + origin;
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
          if (pass == kMaxLayerRefits || !(lowest - plane.d < -gap)) break;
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
          s.center = centre.cast<double>() + origin;
        }
        s.num_neighbors = static_cast<std::uint32_t>(nb.size());
        if (!plane.ok) {
          s.failed = kTooFewPoints;
          continue;
        }
        s.failed = 0;
        s.normal = plane.normal;
        s.tilt_deg = static_cast<float>(v.tilt_deg);
        s.roughness_m = static_cast<float>(v.roughness_m);
        s.height_diff_m = static_cast<float>(v.height_diff_m);
        s.clearance_m = static_cast<float>(v.clearance_m);
        if (gapped.near(centre.x(), centre.y()))
          s.headroom_m =
              detail::measureHeadroom(grid, centre, plane.normal, headroom_radius, gap, headroom_search, layers);
      }
    }
  }
}

Judgement judgeSurfel(const Surfel& s, const CostCritics& critics, double robot_height_m) {
  Judgement j;
  j.failed =
      (s.failed & kTooFewPoints)
          ? static_cast<std::uint8_t>(kTooFewPoints)
          : static_cast<std::uint8_t>(critics.failedCritics(s.critics()) | headroomFlag(s.headroom_m, robot_height_m));
  j.cost = j.failed ? static_cast<float>(critics.params().max_cost) : static_cast<float>(critics.cost(s.critics()));
  return j;
}

void judgeSurfels(std::vector<Surfel>& surfels, const SurfelMapParams& params) {
  const CostCritics critics(params.critics);
  const std::int64_t n = static_cast<std::int64_t>(surfels.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const Judgement j = judgeSurfel(surfels[i], critics, params.min_headroom_m);
    surfels[i].failed = j.failed;
    surfels[i].cost = j.cost;
  }
}

}  // namespace surfel_nav::detail
