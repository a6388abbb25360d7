// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/pcl/from_pcl.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace surfel_nav {

template <typename PointT>
std::vector<Eigen::Vector3d> toPoints(const pcl::PointCloud<PointT>& cloud) {
  std::vector<Eigen::Vector3d> pts(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) pts[i] = {cloud[i].x, cloud[i].y, cloud[i].z};
  return pts;
}

template <typename PointT>
SurfelMap buildSurfelMap(const pcl::PointCloud<PointT>& cloud, const SurfelMapParams& params) {
  return SurfelMap::build(toPoints(cloud), params);
}

#define SURFEL_NAV_INSTANTIATE(T)                                                                     \
  template SURFEL_NAV_PCL_EXPORT std::vector<Eigen::Vector3d> toPoints<T>(const pcl::PointCloud<T>&); \
  template SURFEL_NAV_PCL_EXPORT SurfelMap buildSurfelMap<T>(const pcl::PointCloud<T>&, const SurfelMapParams&);
SURFEL_NAV_INSTANTIATE(pcl::PointXYZ)
SURFEL_NAV_INSTANTIATE(pcl::PointXYZI)
SURFEL_NAV_INSTANTIATE(pcl::PointXYZRGB)
SURFEL_NAV_INSTANTIATE(pcl::PointXYZRGBA)
SURFEL_NAV_INSTANTIATE(pcl::PointNormal)
#undef SURFEL_NAV_INSTANTIATE

}  // namespace surfel_nav
