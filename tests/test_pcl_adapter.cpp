// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Building from PCL clouds of every instantiated point type, and from PCD / PLY files PCL wrote.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "surfel_nav/io/map_io.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/pcl/from_pcl.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

std::vector<Eigen::Vector3d> terrain() {
  return test::heightField(
      -3, 3, -3, 3, 0.05, [](double x, double y) { return 0.2 * std::sin(x) + 0.1 * y; }, 0.01);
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
using PointTypes =
    ::testing::Types<pcl::PointXYZ, pcl::PointXYZI, pcl::PointXYZRGB, pcl::PointXYZRGBA, pcl::PointNormal>;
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
    const SurfelMap m = buildMapFromFile(path);
    ASSERT_EQ(m.size(), reference.size()) << path;
    EXPECT_EQ(m.surfel(5).center, reference.surfel(5).center) << path;
  }
  EXPECT_NEAR(buildMapFromFile(pcd_ascii).size(), reference.size(), reference.size() * 0.01);
  // Double-precision clouds keep UTM-sized coordinates exactly (our PLY writer stores doubles).
  std::vector<Eigen::Vector3d> utm = terrain();
  for (auto& p : utm) p += Eigen::Vector3d(612345.0, 6612345.0, 80.0);
  const std::string ply_double = (dir / "utm.ply").string();
  saveCloud(ply_double, utm);
  const auto back = loadCloud(ply_double);
  ASSERT_EQ(back.size(), utm.size());
  EXPECT_EQ(back[123], utm[123]);
}

// Clouds with more fields than x, y, z, organized and with NaN points, in every encoding PCL writes.
TEST(FromFile, PclFilesWithMoreFieldsReadBackExactly) {
  pcl::PointCloud<pcl::PointXYZRGBNormal> cloud(20, 10);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& p = cloud[i];
    p.x = 0.37f * static_cast<float>(i) - 3.1f;
    p.y = 1.0f / (1.0f + static_cast<float>(i));
    p.z = 612345.25f + static_cast<float>(i % 7);
    p.r = static_cast<std::uint8_t>(i);
    p.normal_x = p.curvature = 0.5f;
  }
  cloud.is_dense = true;
  const auto dir = std::filesystem::temp_directory_path() / ("surfel_nav_pcl_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = [&](const char* name) { return (dir / name).string(); };
  const auto expectSame = [&](const std::string& file, bool exact) {
    const auto pts = loadCloud(file);
    ASSERT_EQ(pts.size(), cloud.size()) << file;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d q = cloud[i].getVector3fMap().cast<double>();
      if (exact) {
        ASSERT_EQ(pts[i], q) << file << " point " << i;
      } else {
        ASSERT_LT((pts[i] - q).norm(), 1e-6 * (1 + q.norm())) << file << " point " << i;
      }
    }
  };
  ASSERT_EQ(pcl::io::savePLYFileBinary(path("n.ply"), cloud), 0);
  ASSERT_EQ(pcl::io::savePLYFileASCII(path("na.ply"), cloud), 0);
  expectSame(path("n.ply"), true);
  expectSame(path("na.ply"), false);
  cloud[3].x = cloud[3].y = cloud[3].z = std::numeric_limits<float>::quiet_NaN();
  cloud.is_dense = false;
  ASSERT_EQ(pcl::io::savePCDFileBinary(path("n.pcd"), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileASCII(path("na.pcd"), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path("nz.pcd"), cloud), 0);
  for (const char* name : {"n.pcd", "na.pcd", "nz.pcd"}) {
    const auto pts = loadCloud(path(name));
    ASSERT_EQ(pts.size(), cloud.size()) << name;
    EXPECT_TRUE(std::isnan(pts[3].x()) && std::isnan(pts[3].y()) && std::isnan(pts[3].z())) << name;
    const bool exact = std::string(name) != "na.pcd";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i == 3) continue;
      const Eigen::Vector3d q = cloud[i].getVector3fMap().cast<double>();
      if (exact) {
        ASSERT_EQ(pts[i], q) << name << " point " << i;
      } else {
        ASSERT_LT((pts[i] - q).norm(), 1e-6 * (1 + q.norm())) << name << " point " << i;
      }
    }
  }
}

}  // namespace
}  // namespace surfel_nav
