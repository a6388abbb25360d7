// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/map/traversability.hpp"

#include <cmath>
#include <numeric>

#include "map/build_stages.hpp"
#include "surfel_nav/errors.hpp"

namespace surfel_nav {
namespace {
/// Two traversable surfels are neighbours of one region within this many d_s horizontally: the diagonal
/// neighbour of a d_s grid (sqrt 2 = 1.41) with a margin for centres off the voxel centres.
constexpr double kRegionReachVoxels = 1.5;
/// Candidates looked at per surfel: the 3 x 3 columns of 1.5 d_s hold at most a few surfels per layer.
constexpr std::size_t kRegionNeighbours = 32;
}  // namespace

Traversability::Traversability(std::shared_ptr<const SurfelMap> map, const RobotModel& robot)
    : map_(std::move(map)), robot_(robot) {
  if (!map_) throw ParameterError("the map pointer is null");
  robot_.validate();
  if (std::abs(map_->params().elevation_m - robot_.elevation_m) > 1e-9)
    throw ParameterError("the map's elevation d_e (" + std::to_string(map_->params().elevation_m) +
                         " m) differs from the robot's (" + std::to_string(robot_.elevation_m) +
                         " m): build the map with robot.mapParams()");
  if (robot_.height_m > map_->params().headroomSearch() + 1e-9)
    throw ParameterError("the robot (height_m " + std::to_string(robot_.height_m) +
                         " m) is taller than the headroom the map measured (" +
                         std::to_string(map_->params().headroomSearch()) + " m): build the map with robot.mapParams()");
  const CostCritics critics(robot_.critics);
  const std::size_t n = map_->size();
  failed_.resize(n);
  cost_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // The same judgement as the build's for its own robot, with this robot's ranges, weights and height.
    const detail::Judgement j = detail::judgeSurfel(map_->surfel(i), critics, robot_.height_m);
    failed_[i] = j.failed;
    cost_[i] = j.cost;
    if (!failed_[i]) traversable_.push_back(static_cast<std::uint32_t>(i));
  }
}

double Traversability::costAt(const Eigen::Vector3d& p) const {
  const SurfacePoint s = occupant(p);
  return s ? cost_[s.surfel] : robot_.critics.max_cost;
}

bool Traversability::traversableAt(const Eigen::Vector3d& p) const {
  const SurfacePoint s = occupant(p);
  return s && traversable(s.surfel);
}

const std::vector<std::int32_t>& Traversability::regions() const {
  std::call_once(regions_once_, [this] {
    const std::size_t n = map_->size();
    std::vector<std::uint32_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    const auto find = [&](std::uint32_t a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    const double ds = map_->params().sampling_voxel_m, reach = kRegionReachVoxels * ds;
    const double max_dz = robot_.max_step_m + reach * std::tan(robot_.maxTiltDeg() * M_PI / 180.0);
    for (std::uint32_t i : traversable_) {
      const Eigen::Vector3d e = map_->elevatedPosition(i);
      for (std::uint32_t j : map_->nearestSurfels(e, kRegionNeighbours, reach + max_dz)) {
        if (j == i || failed_[j]) continue;
        const Eigen::Vector3d d = map_->elevatedPosition(j) - e;
        if (d.head<2>().norm() <= reach && std::abs(d.z()) <= max_dz) {
          const std::uint32_t a = find(i), b = find(j);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);  // smallest index is the root: deterministic
        }
      }
    }
    regions_.assign(n, -1);
    std::vector<std::int32_t> label(n, -1);
    std::int32_t next = 0;
    for (std::uint32_t i : traversable_) {
      const std::uint32_t r = find(i);
      if (label[r] < 0) label[r] = next++;
      regions_[i] = label[r];
    }
  });
  return regions_;
}

std::vector<std::uint32_t> Traversability::regionMembers(std::int32_t r) const {
  const auto& reg = regions();
  std::vector<std::uint32_t> out;
  for (std::uint32_t i : traversable_)
    if (reg[i] == r) out.push_back(i);
  return out;
}

}  // namespace surfel_nav
