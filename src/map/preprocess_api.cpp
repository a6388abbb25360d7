// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The public filters of surfel_nav/map/preprocess.hpp, on top of the map's own preprocessing.
#include "surfel_nav/map/preprocess.hpp"

#include <cmath>
#include <sstream>

#include "map/surfel_map_impl.hpp"
#include "surfel_nav/errors.hpp"

namespace surfel_nav {
namespace {

void requirePositive(double v, const char* what) {
  if (std::isfinite(v) && v > 0.0) return;
  std::ostringstream os;
  os << what << " must be finite and > 0, got " << v;
  throw ParameterError(os.str());
}

}  // namespace

std::vector<Eigen::Vector3d> voxelDownsample(const std::vector<Eigen::Vector3d>& points, double leaf_m) {
  requirePositive(leaf_m, "voxel leaf_m");
  PreprocessParams p;  // voxel filter only: no outlier removal
  p.voxel_leaf_m = leaf_m;
  p.sor_k = 0;
  return detail::preprocess(points, p, nullptr);
}

std::vector<Eigen::Vector3d> quantizeZ(std::vector<Eigen::Vector3d> points, double step_m) {
  requirePositive(step_m, "z quantisation step_m");
  for (Eigen::Vector3d& p : points) {
    const double q = std::round(p.z() / step_m) * step_m;
    if (std::isfinite(q)) p.z() = q;  // z / step_m beyond double range: z is already coarser than the grid
  }
  return points;
}

}  // namespace surfel_nav
