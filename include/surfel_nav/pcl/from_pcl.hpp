// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// PCL adapter. PCL types are only forward-declared here, so including this header costs no PCL template
// code; the conversions are instantiated in the library for pcl::PointXYZ, PointXYZI, PointXYZRGB,
// PointXYZRGBA and PointNormal.

#include <memory>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/pcl/export.hpp"

namespace pcl {
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace surfel_nav {

/// @brief The x, y, z of a PCL cloud as world-frame doubles (non-finite points are kept).
template <typename PointT>
SURFEL_NAV_PCL_EXPORT std::vector<Eigen::Vector3d> toPoints(const pcl::PointCloud<PointT>& cloud);

/// @brief Builds the surfel map of a PCL cloud (any point type with x, y, z among the instantiated ones).
template <typename PointT>
SURFEL_NAV_PCL_EXPORT SurfelMap buildSurfelMap(const pcl::PointCloud<PointT>& cloud,
                                               const SurfelMapParams& params = {});

/// @brief Same, from a `pcl::PointCloud<PointT>::ConstPtr`. @throws CloudError for a null pointer.
template <typename PointT>
SurfelMap buildSurfelMap(const std::shared_ptr<const pcl::PointCloud<PointT>>& cloud,
                         const SurfelMapParams& params = {}) {
  if (!cloud) throw CloudError("the cloud pointer is null");
  return buildSurfelMap<PointT>(*cloud, params);
}

/// @brief Same, from a `pcl::PointCloud<PointT>::Ptr`. @throws CloudError for a null pointer.
template <typename PointT>
SurfelMap buildSurfelMap(const std::shared_ptr<pcl::PointCloud<PointT>>& cloud, const SurfelMapParams& params = {}) {
  if (!cloud) throw CloudError("the cloud pointer is null");
  return buildSurfelMap<PointT>(*cloud, params);
}

}  // namespace surfel_nav
