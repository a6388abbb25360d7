// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <numeric>

#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"

namespace surfel_nav::detail {
namespace {

/// Centroid of the points in each voxel of side `leaf`, in voxel-key order (deterministic).
std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& in, double leaf) {
  if (in.empty()) return {};
  Eigen::Vector3d lo = in.front();
  for (const auto& p : in) lo = lo.cwiseMin(p);
  struct Key {
    std::int64_t x, y, z;
    bool operator<(const Key& o) const { return x < o.x || (x == o.x && (y < o.y || (y == o.y && z < o.z))); }
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  std::vector<Key> keys(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector3d q = ((in[i] - lo) / leaf).array().floor();
    if (!(q.maxCoeff() < 0x1p62))  // the voxel index must fit int64
      throw CloudError("voxel down-sampling: the cloud spans more than 2^62 voxels of " + std::to_string(leaf) +
                       " m; crop it or remove far outliers");
    keys[i] = {static_cast<std::int64_t>(q.x()), static_cast<std::int64_t>(q.y()), static_cast<std::int64_t>(q.z())};
  }
  std::vector<std::uint32_t> order(in.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::vector<Eigen::Vector3d> out;
  for (std::size_t s = 0; s < order.size();) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t e = s;
    for (; e < order.size() && keys[order[e]] == keys[order[s]]; ++e) sum += in[order[e]] - lo;
    out.push_back(lo + sum / static_cast<double>(e - s));
    s = e;
  }
  return out;
}

struct CloudAdaptor {
  const std::vector<Eigen::Vector3d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};

/// PCL-style statistical outlier removal: mean distance to k neighbours against mean + stddev * sigma.
/// Identical points are merged first (a k-d tree cannot split a stack of duplicates, which would make every
/// query scan the whole stack): each unique point carries its multiplicity, and its copies count as
/// neighbours at distance 0.
std::vector<Eigen::Vector3d> removeOutliers(const std::vector<Eigen::Vector3d>& in, int k, double stddev) {
  if (in.size() <= static_cast<std::size_t>(k)) return in;
  std::vector<std::uint32_t> order(in.size());
  std::iota(order.begin(), order.end(), 0u);
  const auto less = [&](std::uint32_t a, std::uint32_t b) {
    return std::lexicographical_compare(in[a].data(), in[a].data() + 3, in[b].data(), in[b].data() + 3);
  };
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return less(a, b) || (!less(b, a) && a < b); });
  std::vector<Eigen::Vector3d> unique;
  std::vector<std::uint32_t> count, unique_of(in.size());
  for (std::size_t s = 0; s < order.size(); ++s) {
    if (s == 0 || in[order[s]] != in[order[s - 1]]) {
      unique.push_back(in[order[s]]);
      count.push_back(0);
    }
    ++count.back();
    unique_of[order[s]] = static_cast<std::uint32_t>(unique.size() - 1);
  }
  // A point with a coordinate beyond kFarM is an outlier without a search: its squared distances to the
  // cloud may overflow, and the k-d tree prunes badly on them; queries from such points visited most of the
  // tree (a cloud of random doubles: 160 000 points took 43 s). Within kFarM every squared distance is finite
  // (3 (2 kFarM)^2 < DBL_MAX). Such a point lies 1e150 m out, far beyond the extent any map may span, so the
  // rule drops nothing a map could keep.
  constexpr double kFarM = 1e150;
  std::vector<Eigen::Vector3d> near;          // the unique points within kFarM: the k-d tree's points
  std::vector<std::uint32_t> unique_of_near;  // near index -> unique index
  for (std::size_t u = 0; u < unique.size(); ++u)
    if (unique[u].cwiseAbs().maxCoeff() <= kFarM) {
      near.push_back(unique[u]);
      unique_of_near.push_back(static_cast<std::uint32_t>(u));
    }
  CloudAdaptor adaptor{near};
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::size_t>;
  Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  if (!near.empty()) tree.buildIndex();
  const std::size_t q = std::min<std::size_t>(near.size(), static_cast<std::size_t>(k) + 1);
  std::vector<double> mean_u(unique.size(), std::numeric_limits<double>::infinity());
#pragma omp parallel
  {
    std::vector<std::size_t> idx(q);
    std::vector<double> d2(q);
#pragma omp for schedule(static)
    for (std::int64_t v = 0; v < static_cast<std::int64_t>(near.size()); ++v) {
      const std::size_t u = unique_of_near[static_cast<std::size_t>(v)];
      const std::size_t found = tree.knnSearch(near[static_cast<std::size_t>(v)].data(), q, idx.data(), d2.data());
      // The point's own copies first (distance 0), then the other unique points with their multiplicities.
      std::size_t taken = std::min<std::size_t>(count[u] - 1, static_cast<std::size_t>(k));
      double sum = 0.0;
      for (std::size_t j = 0; j < found && taken < static_cast<std::size_t>(k); ++j) {
        if (idx[j] == static_cast<std::size_t>(v)) continue;
        const std::size_t use =
            std::min<std::size_t>(count[unique_of_near[idx[j]]], static_cast<std::size_t>(k) - taken);
        sum += static_cast<double>(use) * std::sqrt(d2[j]);
        taken += use;
      }
      // Fewer than k neighbours (the cloud has more than k points, the others beyond kFarM): the mean distance
      // is infinite.
      if (taken == static_cast<std::size_t>(k)) mean_u[u] = sum / static_cast<double>(taken);
    }
  }
  // A point with an infinite mean distance (beyond kFarM, or without k neighbours within it) is an outlier
  // and stays out of the statistics: an infinite value would make them NaN (dropping every point), a mean
  // distance of ~1e151 m would stretch the limit until every real outlier stays.
  // Squares of finite doubles fit long double (x87 extended: exponent up to 16383).
  long double mu = 0.0L, var = 0.0L;
  std::size_t n_finite = 0;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (std::isfinite(mean_u[unique_of[i]])) {
      mu += mean_u[unique_of[i]];
      ++n_finite;
    }
  if (n_finite == 0) return {};
  mu /= static_cast<long double>(n_finite);
  for (std::size_t i = 0; i < in.size(); ++i)
    if (std::isfinite(mean_u[unique_of[i]])) {
      const long double d = mean_u[unique_of[i]] - mu;
      var += d * d;
    }
  const long double sigma = std::sqrt(var / static_cast<long double>(n_finite > 1 ? n_finite - 1 : 1));
  const long double limit = mu + static_cast<long double>(stddev) * sigma;
  std::vector<Eigen::Vector3d> out;
  out.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    if (std::isfinite(mean_u[unique_of[i]]) && mean_u[unique_of[i]] <= limit) out.push_back(in[i]);
  return out;
}

}  // namespace

std::vector<Eigen::Vector3d> preprocess(const std::vector<Eigen::Vector3d>& in, const PreprocessParams& p,
                                        std::size_t* finite_count) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(in.size());
  for (const auto& q : in)
    if (q.allFinite()) out.push_back(q);
  if (finite_count) *finite_count = out.size();
  if (p.voxel_leaf_m > 0.0) out = voxelDownsample(out, p.voxel_leaf_m);
  if (p.sor_k > 0) out = removeOutliers(out, p.sor_k, p.sor_stddev);
  return out;
}

}  // namespace surfel_nav::detail
