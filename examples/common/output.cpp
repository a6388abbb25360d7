// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "output.hpp"

#include <surfel_nav/io/atomic_file.hpp>

#include <surfel_nav/errors.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "cli.hpp"

namespace surfel_nav::tools {

void ensureDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw UsageError("output directory '" + dir + "' exists and is not a directory");
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) throw UsageError("cannot create output directory '" + dir + "': " + ec.message());
}

std::string joinPath(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

void writeTextFile(const std::string& path, const std::string& text) {
  surfel_nav::writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

void writeJson(const std::string& path, const nlohmann::ordered_json& j) { writeTextFile(path, j.dump(2) + "\n"); }

void removeIfExists(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

double rounded(double v, int decimals) {
  if (!std::isfinite(v)) return v;
  const double f = std::pow(10.0, decimals);
  return std::round(v * f) / f;
}

}  // namespace surfel_nav::tools
