// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Building from PCL clouds of every instantiated point type, and from PCD / PLY files PCL wrote.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <filesystem>

#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/pcl/from_pcl.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

std::vector<Eigen::Vector3d> terrain() {
  return test::heightField(-3, 3, -3, 3, 0.05, [](double x, double y) { return 0.2 * std::sin(x) + 0.1 * y; }, 0.01);
}

template <class PointT>
typename pcl::PointCloud<PointT>::Ptr toPcl(const std::vector<Eigen::Vector3d>& pts) {
  typename pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
  for (const auto& p : pts) {
    PointT q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    cloud->push_back(q);
  }
  return cloud;
}

template <class PointT>
class FromPcl : public ::testing::Test {};
using PointTypes = ::testing::Types<pcl::PointXYZ, pcl::PointXYZI, pcl::PointXYZRGB, pcl::PointXYZRGBA, pcl::PointNormal>;
TYPED_TEST_SUITE(FromPcl, PointTypes);

TYPED_TEST(FromPcl, BuildsTheSameMapAsThePointVector) {
  const auto pts = terrain();
  const auto cloud = toPcl<TypeParam>(pts);
  std::vector<Eigen::Vector3d> as_float;
  for (const auto& p : pts)  // PCL stores float: round each coordinate as the cloud does
    as_float.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  const SurfelMap reference = SurfelMap::build(as_float);
  const typename pcl::PointCloud<TypeParam>::ConstPtr const_cloud = cloud;
  const SurfelMap from_ptr = buildSurfelMap<TypeParam>(cloud);
  const SurfelMap from_const = buildSurfelMap<TypeParam>(const_cloud);
  const SurfelMap from_ref = buildSurfelMap(*cloud);
  for (const SurfelMap* m : {&from_ptr, &from_const, &from_ref}) {
    ASSERT_EQ(m->size(), reference.size());
    EXPECT_EQ(m->surfel(11).center, reference.surfel(11).center);
    EXPECT_EQ(m->surfel(11).cost, reference.surfel(11).cost);
  }
  const typename pcl::PointCloud<TypeParam>::ConstPtr null;
  EXPECT_THROW(buildSurfelMap<TypeParam>(null), CloudError);
}

TEST(FromFile, PcdAndPlyWrittenByPclGiveTheSameMap) {
  const auto cloud = toPcl<pcl::PointXYZ>(terrain());
  const auto dir = std::filesystem::temp_directory_path() / ("surfel_nav_pcl_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string pcd = (dir / "t.pcd").string(), pcd_ascii = (dir / "ta.pcd").string(),
                    pcd_z = (dir / "tz.pcd").string(), ply = (dir / "t.ply").string();
  ASSERT_EQ(pcl::io::savePCDFileBinary(pcd, *cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileASCII(pcd_ascii, *cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(pcd_z, *cloud), 0);
  ASSERT_EQ(pcl::io::savePLYFileBinary(ply, *cloud), 0);
  const SurfelMap reference = buildSurfelMap(*cloud);
  for (const auto& path : {pcd, pcd_z, ply}) {
    const SurfelMap m = SurfelMap::fromFile(path);
    ASSERT_EQ(m.size(), reference.size()) << path;
    EXPECT_EQ(m.surfel(5).center, reference.surfel(5).center) << path;
  }
  EXPECT_NEAR(SurfelMap::fromFile(pcd_ascii).size(), reference.size(), reference.size() * 0.01);
  // Double-precision clouds keep UTM-sized coordinates exactly (our PLY writer stores doubles).
  std::vector<Eigen::Vector3d> utm = terrain();
  for (auto& p : utm) p += Eigen::Vector3d(612345.0, 6612345.0, 80.0);
  const std::string ply_double = (dir / "utm.ply").string();
  saveCloud(ply_double, utm);
  const auto back = loadCloud(ply_double);
  ASSERT_EQ(back.size(), utm.size());
  EXPECT_EQ(back[123], utm[123]);
}

}  // namespace
}  // namespace surfel_nav
