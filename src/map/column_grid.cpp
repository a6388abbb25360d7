// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "map/column_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "surfel_nav/errors.hpp"

namespace surfel_nav::detail {

void ColumnGrid::setExtent(float xmax, float ymax, float cell, std::size_t max_columns) {
  cell_ = cell;
  inv_cell_ = 1.f / cell;
  const double nxd = std::floor(xmax * inv_cell_) + 1.0, nyd = std::floor(ymax * inv_cell_) + 1.0;
  if (!(nxd * nyd <= static_cast<double>(max_columns))) {
    std::ostringstream msg;
    msg << "the cloud spans " << xmax << " m x " << ymax << " m, which needs " << nxd * nyd << " grid columns of "
        << cell << " m (limit " << max_columns << "); crop the cloud or use a larger voxel size";
    throw CloudError(msg.str());
  }
  nx_ = static_cast<int>(nxd);
  ny_ = static_cast<int>(nyd);
  const std::size_t slots = static_cast<std::size_t>(nx_) * ny_ + 1;
  begin_.clear();
  reserveLarge(begin_, slots);
  begin_.assign(slots, 0);
  x_.clear();
  y_.clear();
  z_.clear();
  ids_.clear();
}

void ColumnGrid::sortColumnsByZ() {
  // Columns up to this many points are sorted by insertion (most columns of ground hold a few points).
  constexpr std::uint32_t kShortColumn = 32;
  const std::int64_t ncols = static_cast<std::int64_t>(columns());
  const bool with_ids = !ids_.empty();
#pragma omp parallel
  {
    std::vector<std::uint32_t> order;
    std::vector<float> tmp;
    std::vector<std::uint32_t> tmp_ids;
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t c = 0; c < ncols; ++c) {
      const std::uint32_t b = begin_[c], e = begin_[c + 1], k = e - b;
      if (k < 2 || std::is_sorted(z_.begin() + b, z_.begin() + e)) continue;
      order.resize(k);
      std::iota(order.begin(), order.end(), 0u);
      const auto lower = [&](std::uint32_t u, std::uint32_t v) { return z_[b + u] < z_[b + v]; };
      if (k <= kShortColumn) {  // insertion sort: stable, as std::stable_sort, without its buffer per column
        for (std::uint32_t j = 1; j < k; ++j) {
          const std::uint32_t u = order[j];
          std::uint32_t i = j;
          for (; i > 0 && lower(u, order[i - 1]); --i) order[i] = order[i - 1];
          order[i] = u;
        }
      } else {
        std::stable_sort(order.begin(), order.end(), lower);
      }
      tmp.resize(k);
      for (std::vector<float>* a : {&x_, &y_, &z_}) {
        if (a->empty()) continue;  // built without x, y
        for (std::uint32_t j = 0; j < k; ++j) tmp[j] = (*a)[b + order[j]];
        std::copy(tmp.begin(), tmp.end(), a->begin() + b);
      }
      if (with_ids) {
        tmp_ids.resize(k);
        for (std::uint32_t j = 0; j < k; ++j) tmp_ids[j] = ids_[b + order[j]];
        std::copy(tmp_ids.begin(), tmp_ids.end(), ids_.begin() + b);
      }
    }
  }
}

void ColumnGrid::buildTiles() {
  tnx_ = (nx_ + kTile - 1) / kTile;
  const int tny = (ny_ + kTile - 1) / kTile;
  const float inf = std::numeric_limits<float>::infinity();
  tiles_.assign(static_cast<std::size_t>(tnx_) * tny, ZRange{inf, -inf});
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
      if (begin_[c] == begin_[c + 1]) continue;
      ZRange& t = tiles_[static_cast<std::size_t>(iy / kTile) * tnx_ + ix / kTile];
      t.lo = std::min(t.lo, z_[begin_[c]]);  // columns are sorted by z
      t.hi = std::max(t.hi, z_[begin_[c + 1] - 1]);
    }
}

}  // namespace surfel_nav::detail
