// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace surfel_nav::detail {

/// @brief Points binned into a dense 2-D grid of square columns (local frame, x and y >= 0), each column
/// sorted by z. A column holds every layer above its cell, so a query over (x, y, z-window) reaches the
/// deck of a bridge without touching the road below. Immutable after build(); queries are thread-safe.
class ColumnGrid {
public:
  /// @brief Bins `pts` (local frame, x, y >= 0) into columns of side `cell`. Deterministic: slots are
  /// ordered by (column, z, input index). @throws CloudError when more than `max_columns` columns are needed.
  void build(const std::vector<Eigen::Vector3f>& pts, float cell, std::size_t max_columns);

  /// Calls f(slot) for each point in the columns touched by the square [x +- r] x [y +- r] with z in
  /// [zlo, zhi]; the caller tests the exact shape.
  template <class F>
  void forEachInBox(float x, float y, float r, float zlo, float zhi, F&& f) const {
    if (nx_ == 0) return;
    // Clamp in floating point before converting: a huge radius must not overflow int.
    const auto col = [this](float v, int n) {
      return static_cast<int>(std::clamp(std::floor(v * inv_cell_), -1.f, static_cast<float>(n)));
    };
    const int ix0 = std::max(0, col(x - r, nx_)), ix1 = std::min(nx_ - 1, col(x + r, nx_));
    const int iy0 = std::max(0, col(y - r, ny_)), iy1 = std::min(ny_ - 1, col(y + r, ny_));
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
        const float* zb = z_.data() + begin_[c];
        const float* ze = z_.data() + begin_[c + 1];
        const float* it = (ze - zb > 8) ? std::lower_bound(zb, ze, zlo) : zb;
        for (; it != ze; ++it) {
          if (*it < zlo) continue;
          if (*it > zhi) break;
          f(static_cast<std::uint32_t>(it - z_.data()));
        }
      }
    }
  }

  std::size_t size() const { return ids_.size(); }
  float cell() const { return cell_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  /// Slot range [begin, end) of column (ix, iy).
  std::uint32_t columnBegin(std::size_t c) const { return begin_[c]; }
  std::uint32_t columnEnd(std::size_t c) const { return begin_[c + 1]; }
  std::size_t columns() const { return begin_.empty() ? 0 : begin_.size() - 1; }
  const Eigen::Vector3f& point(std::uint32_t slot) const { return pts_[slot]; }
  std::uint32_t id(std::uint32_t slot) const { return ids_[slot]; }
  std::size_t memoryBytes() const {
    return pts_.capacity() * sizeof(Eigen::Vector3f) + ids_.capacity() * 4 + z_.capacity() * 4 + begin_.capacity() * 4;
  }

private:
  float cell_ = 1.f, inv_cell_ = 1.f;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> begin_;   // nx*ny + 1
  std::vector<Eigen::Vector3f> pts_;   // slot order
  std::vector<std::uint32_t> ids_;     // input index of each slot
  std::vector<float> z_;               // pts_[slot].z(), contiguous for the binary search
};

}  // namespace surfel_nav::detail
