// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "micro_reference.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#if SURFEL_NAV_HAVE_FCL_OCTOMAP
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>
#endif

namespace surfel_nav {
namespace bench {

bool haveOctomapReference() { return SURFEL_NAV_HAVE_FCL_OCTOMAP != 0; }

#if SURFEL_NAV_HAVE_FCL_OCTOMAP
struct OctomapBoxChecker::Impl {
  std::shared_ptr<octomap::OcTree> octree;
  std::unique_ptr<fcl::CollisionObjectd> map, box;
  double clearance = 0.0, height = 0.0;
};

OctomapBoxChecker::OctomapBoxChecker(const std::vector<Eigen::Vector3d>& cloud, double resolution_m,
                                     const RobotModel& robot)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->octree = std::make_shared<octomap::OcTree>(resolution_m);
  for (const Eigen::Vector3d& p : cloud)
    impl_->octree->updateNode(
        octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())), true,
        /*lazy_eval=*/true);
  impl_->octree->updateInnerOccupancy();
  auto geometry = std::make_shared<fcl::OcTreed>(std::shared_ptr<const octomap::OcTree>(impl_->octree));
  impl_->map = std::make_unique<fcl::CollisionObjectd>(geometry);
  impl_->clearance = robot.groundClearance();
  impl_->height = robot.height_m;
  auto box = std::make_shared<fcl::Boxd>(robot.length_m, robot.width_m, robot.height_m - robot.groundClearance());
  impl_->box = std::make_unique<fcl::CollisionObjectd>(box);
  build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool OctomapBoxChecker::free(const Eigen::Vector3d& ground, const Eigen::Vector3d& normal, double yaw) const {
  // The box stands on the ground's plane: its z axis along the normal, its x axis the heading.
  const Eigen::Quaterniond tilt = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal);
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.linear() = (tilt * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  pose.translation() = ground + 0.5 * (impl_->clearance + impl_->height) * normal;
  impl_->box->setTransform(pose);
  fcl::CollisionRequestd request;  // the first contact answers
  fcl::CollisionResultd result;
  fcl::collide(impl_->box.get(), impl_->map.get(), request, result);
  return !result.isCollision();
}

std::size_t OctomapBoxChecker::leaves() const { return impl_->octree->getNumLeafNodes(); }
#else
struct OctomapBoxChecker::Impl {};
OctomapBoxChecker::OctomapBoxChecker(const std::vector<Eigen::Vector3d>&, double, const RobotModel&) {
  throw std::runtime_error("bench_micro was built without FCL and OctoMap (libfcl-dev, liboctomap-dev)");
}
bool OctomapBoxChecker::free(const Eigen::Vector3d&, const Eigen::Vector3d&, double) const { return false; }
std::size_t OctomapBoxChecker::leaves() const { return 0; }
#endif
OctomapBoxChecker::~OctomapBoxChecker() = default;

struct KdTreeSurfaceQuery::Impl {
  std::shared_ptr<const SurfelMap> map;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  std::vector<Eigen::Vector3d> elevated;
  double reach = 0.0;
  mutable std::vector<int> indices;
  mutable std::vector<float> sq_distances;
  mutable std::vector<double> offsets;
  double layer_gap = 0.0;  // surfaceNear()'s: surfaces closer than this vertically are one layer
};

KdTreeSurfaceQuery::KdTreeSurfaceQuery(std::shared_ptr<const SurfelMap> map) : impl_(std::make_unique<Impl>()) {
  impl_->map = std::move(map);
  const SurfelMap& m = *impl_->map;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(m.size());
  impl_->elevated.reserve(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    const Eigen::Vector3d e = m.elevatedPosition(i);
    impl_->elevated.push_back(e);
    cloud->push_back(pcl::PointXYZ(static_cast<float>(e.x()), static_cast<float>(e.y()), static_cast<float>(e.z())));
  }
  impl_->tree.setInputCloud(cloud);
  impl_->reach = m.params().surfaceReach();
  impl_->layer_gap = 1.5 * (m.params().layer_gap_m + m.stats().z_quantum_m);
}

KdTreeSurfaceQuery::~KdTreeSurfaceQuery() = default;

std::uint32_t KdTreeSurfaceQuery::near(const Eigen::Vector3d& p, double max_vertical_m) const {
  const SurfelMap& m = *impl_->map;
  const double reach = impl_->reach;
  // Every centre surfaceNear() looks at: within reach across and max_vertical + 2 reach up or down.
  const double radius = std::hypot(reach, max_vertical_m + 2.0 * reach);
  const pcl::PointXYZ q(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  impl_->tree.radiusSearch(q, radius, impl_->indices, impl_->sq_distances);
  // surfaceNear()'s rule: the layer whose elevated plane passes nearest to p vertically, then within that layer
  // the horizontally nearest centre.
  impl_->offsets.clear();
  double best_dz = std::numeric_limits<double>::infinity();
  for (const int k : impl_->indices) {
    const Eigen::Vector3d& c = impl_->elevated[static_cast<std::size_t>(k)];
    double dz = std::numeric_limits<double>::infinity();
    if ((c - p).head<2>().squaredNorm() <= reach * reach) {
      const Eigen::Vector3d n = m.surfel(static_cast<std::size_t>(k)).normal.cast<double>();
      if (n.z() > 1e-6) dz = std::abs(p.z() - (c.z() - (n.x() * (p.x() - c.x()) + n.y() * (p.y() - c.y())) / n.z()));
    }
    impl_->offsets.push_back(dz);
    best_dz = std::min(best_dz, dz);
  }
  if (!(best_dz <= max_vertical_m)) return SurfacePoint::kNone;
  std::uint32_t best = SurfacePoint::kNone;
  double best_lat = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < impl_->indices.size(); ++t) {
    if (impl_->offsets[t] > best_dz + impl_->layer_gap) continue;
    const auto k = static_cast<std::uint32_t>(impl_->indices[t]);
    const double lat = (impl_->elevated[k] - p).head<2>().squaredNorm();
    if (lat < best_lat || (lat == best_lat && k < best)) {
      best_lat = lat;
      best = k;
    }
  }
  return best;
}

}  // namespace bench
}  // namespace surfel_nav
