// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/io/cloud_io.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sys/stat.h>

#include "io/path_util.hpp"
#include "io/readers.hpp"
#include "surfel_nav/errors.hpp"

namespace surfel_nav {

std::vector<Eigen::Vector3d> loadCloud(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw IoError("cannot read '" + path + "': it is a directory");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IoError("cannot read '" + path + "': " + std::strerror(errno));
  }
  const std::string ext = detail::extensionOf(path);
  if (ext == "pcd") return detail::readPcd(path);
  if (ext == "ply") return detail::readPly(path);
  throw IoError("cannot read '" + path + "': unknown extension '" + ext + "' (expected .pcd or .ply)");
}

void saveCloud(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  const std::string ext = detail::extensionOf(path);
  if (ext != "pcd" && ext != "ply") throw IoError("cannot write '" + path + "': the extension must be .pcd or .ply");
  writeFileAtomically(path, [&](std::ostream& out) {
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

std::vector<Eigen::Vector3d> parseCloud(std::string_view bytes, const std::string& name) {
  const std::string ext = detail::extensionOf(name);
  if (ext == "pcd") return detail::parsePcd(bytes, name);
  if (ext == "ply") return detail::parsePly(bytes, name);
  throw IoError("cannot read '" + name + "': unknown extension '" + ext + "' (expected .pcd or .ply)");
}

}  // namespace surfel_nav
