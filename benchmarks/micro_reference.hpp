// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

// The published approach's queries, for bench_micro's reference_* benchmarks (issue 13): the robot box tested
// with FCL against an OctoMap octree of the cloud (how the paper's implementation checks a state), and the
// nearest surface found with PCL's KdTreeFLANN::radiusSearch over the surfels. FCL, OctoMap and PCL stay in
// micro_reference.cpp.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/map/surfel_map.hpp"

namespace surfel_nav {
namespace bench {

/// True when bench_micro was built with FCL and OctoMap (Debian libfcl-dev, liboctomap-dev).
bool haveOctomapReference();

/// The robot's body box, footprint x [clearance, height] over the ground, tested against an OctoMap of the cloud
/// (every point an occupied leaf of `resolution_m`) with fcl::collide.
class OctomapBoxChecker {
public:
  OctomapBoxChecker(const std::vector<Eigen::Vector3d>& cloud, double resolution_m, const RobotModel& robot);
  ~OctomapBoxChecker();
  OctomapBoxChecker(const OctomapBoxChecker&) = delete;
  OctomapBoxChecker& operator=(const OctomapBoxChecker&) = delete;
  /// Whether the box standing on the ground point `ground` (tilted to the ground's unit `normal`, turned to
  /// heading `yaw`) is free of occupied leaves.
  bool free(const Eigen::Vector3d& ground, const Eigen::Vector3d& normal, double yaw) const;
  std::size_t leaves() const;
  double buildSeconds() const { return build_s_; }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double build_s_ = 0.0;
};

/// SurfelMap::surfaceNear() the PCL way: a KdTreeFLANN over the elevated surfel centres, radiusSearch around the
/// query with a radius that holds every centre surfaceNear() could pick (surfaceReach() across, the vertical
/// window plus the reach of a plane tilted up to 45 degrees), then the same rule on the candidates: centre
/// within surfaceReach() horizontally, elevated plane nearest the query vertically, within `max_vertical_m`.
class KdTreeSurfaceQuery {
public:
  explicit KdTreeSurfaceQuery(std::shared_ptr<const SurfelMap> map);
  ~KdTreeSurfaceQuery();
  KdTreeSurfaceQuery(const KdTreeSurfaceQuery&) = delete;
  KdTreeSurfaceQuery& operator=(const KdTreeSurfaceQuery&) = delete;
  /// The surfel index surfaceNear() would return, or SurfacePoint::kNone.
  std::uint32_t near(const Eigen::Vector3d& p, double max_vertical_m) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bench
}  // namespace surfel_nav
