// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/column_grid.hpp"

#include <numeric>
#include <sstream>

#include "surfel_nav/errors.hpp"

namespace surfel_nav::detail {

void ColumnGrid::build(const std::vector<Eigen::Vector3f>& pts, float cell, std::size_t max_columns) {
  cell_ = cell;
  inv_cell_ = 1.f / cell;
  float xmax = 0.f, ymax = 0.f;
  for (const auto& p : pts) {
    xmax = std::max(xmax, p.x());
    ymax = std::max(ymax, p.y());
  }
  const double nxd = std::floor(xmax * inv_cell_) + 1.0, nyd = std::floor(ymax * inv_cell_) + 1.0;
  if (nxd * nyd > static_cast<double>(max_columns)) {
    std::ostringstream msg;
    msg << "the cloud spans " << xmax << " m x " << ymax << " m, which needs " << nxd * nyd << " grid columns of "
        << cell << " m (limit " << max_columns << "); crop the cloud or use a larger voxel size";
    throw CloudError(msg.str());
  }
  nx_ = static_cast<int>(nxd);
  ny_ = static_cast<int>(nyd);
  const std::size_t ncols = static_cast<std::size_t>(nx_) * ny_;
  const std::size_t n = pts.size();

  std::vector<std::uint32_t> col(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
    const int ix = std::min(nx_ - 1, std::max(0, static_cast<int>(pts[i].x() * inv_cell_)));
    const int iy = std::min(ny_ - 1, std::max(0, static_cast<int>(pts[i].y() * inv_cell_)));
    col[i] = static_cast<std::uint32_t>(static_cast<std::size_t>(iy) * nx_ + ix);
  }
  begin_.assign(ncols + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++begin_[col[i] + 1];
  std::partial_sum(begin_.begin(), begin_.end(), begin_.begin());
  ids_.resize(n);
  {
    std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) ids_[fill[col[i]]++] = static_cast<std::uint32_t>(i);
  }
  // Sort each column by (z, index): columns are independent, so the result does not depend on threads.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::int64_t c = 0; c < static_cast<std::int64_t>(ncols); ++c) {
    auto b = ids_.begin() + begin_[c], e = ids_.begin() + begin_[c + 1];
    if (e - b > 1)
      std::sort(b, e, [&](std::uint32_t a, std::uint32_t bb) {
        return pts[a].z() < pts[bb].z() || (pts[a].z() == pts[bb].z() && a < bb);
      });
  }
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t s = 0; s < static_cast<std::int64_t>(n); ++s) {
    const Eigen::Vector3f& p = pts[ids_[s]];
    x_[s] = p.x();
    y_[s] = p.y();
    z_[s] = p.z();
  }
}

}  // namespace surfel_nav::detail
