// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/io/cloud_io.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sys/stat.h>

#include "io/atomic_file.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/surfel_map.hpp"

namespace surfel_nav {
namespace {

/// Offset and type of field `name` in a PCLPointCloud2, or throws.
const pcl::PCLPointField& field(const pcl::PCLPointCloud2& c, const char* name, const std::string& path) {
  for (const auto& f : c.fields)
    if (f.name == name) {
      if (f.datatype != pcl::PCLPointField::FLOAT32 && f.datatype != pcl::PCLPointField::FLOAT64)
        throw IoError("cannot read '" + path + "': field '" + name + "' is not float or double");
      const std::size_t size = f.datatype == pcl::PCLPointField::FLOAT32 ? 4 : 8;
      if (static_cast<std::size_t>(f.offset) + size > c.point_step)
        throw IoError("cannot read '" + path + "': field '" + name + "' lies outside the point record");
      return f;
    }
  throw IoError("cannot read '" + path + "': no '" + name + "' field (a cloud needs x, y, z)");
}

double readAs(const std::uint8_t* p, std::uint8_t type) {
  if (type == pcl::PCLPointField::FLOAT32) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return v;
}

}  // namespace

std::vector<Eigen::Vector3d> loadCloud(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IoError("cannot read '" + path + "': it is a directory");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  }
  const std::string ext = detail::extensionOf(path);
  pcl::PCLPointCloud2 cloud;
  const auto verbosity = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // our exception carries the reason
  int rc = -1;
  try {
    if (ext == "pcd") {
      pcl::PCDReader reader;
      rc = reader.read(path, cloud);
    } else if (ext == "ply") {
      pcl::PLYReader reader;
      rc = reader.read(path, cloud);
    } else {
      pcl::console::setVerbosityLevel(verbosity);
      throw IoError("cannot read '" + path + "': unknown extension '" + ext + "' (expected .pcd or .ply)");
    }
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    pcl::console::setVerbosityLevel(verbosity);
    throw IoError("cannot read '" + path + "': malformed " + ext + " file (" + e.what() + ")");
  }
  pcl::console::setVerbosityLevel(verbosity);
  if (rc < 0) throw IoError("cannot read '" + path + "': malformed or truncated " + ext + " file");
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (n > 0 && (cloud.point_step == 0 || cloud.data.size() < n * cloud.point_step))
    throw IoError("cannot read '" + path + "': truncated " + ext + " file (data shorter than its header says)");
  const auto& fx = field(cloud, "x", path);
  const auto& fy = field(cloud, "y", path);
  const auto& fz = field(cloud, "z", path);
  std::vector<Eigen::Vector3d> pts(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* rec = cloud.data.data() + i * cloud.point_step;
    pts[i] = {readAs(rec + fx.offset, fx.datatype), readAs(rec + fy.offset, fy.datatype),
              readAs(rec + fz.offset, fz.datatype)};
  }
  return pts;
}

void saveCloud(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  const std::string ext = detail::extensionOf(path);
  if (ext != "pcd" && ext != "ply") throw IoError("cannot write '" + path + "': the extension must be .pcd or .ply");
  detail::writeFileAtomically(path, [&](std::ostream& out) {
    if (ext == "pcd") {
      out << "# .PCD v0.7 - surfel_nav\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
          << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA binary\n";
      std::vector<float> buf(points.size() * 3);
      for (std::size_t i = 0; i < points.size(); ++i)
        for (int k = 0; k < 3; ++k) buf[3 * i + k] = static_cast<float>(points[i][k]);
      out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size() * sizeof(float)));
    } else {
      out << "ply\nformat binary_little_endian 1.0\nelement vertex " << points.size()
          << "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
      out.write(reinterpret_cast<const char*>(points.data()),
                static_cast<std::streamsize>(points.size() * sizeof(Eigen::Vector3d)));
    }
  });
}

SurfelMap SurfelMap::fromFile(const std::string& cloud_path, const SurfelMapParams& params) {
  params.validate();  // report bad parameters before reading a large file
  return build(loadCloud(cloud_path), params);
}

}  // namespace surfel_nav
