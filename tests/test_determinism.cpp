// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Determinism across processes and thread counts: the same cloud, parameters, seed and planner give the same
// saved map file, byte for byte, and the same paths, bit for bit, with 1 and with 2 OpenMP threads for the
// map build; the same scene 600 km east and 6600 km north gives the same paths, shifted. Each run is a fresh
// process (determinism_probe), because ompl::RNG::setSeed() only works before the first OMPL generator.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const char* const kPaths[] = {"rrtconnect", "rrtconnect_simplified", "rrtstar"};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Runs the probe once (a fresh process) and returns its output prefix.
std::string runProbe(const std::string& name, int threads, const std::string& offset = "") {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("surfel_nav_determinism_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  const std::string out = (dir / name).string();
  const std::string cmd = std::string("'") + SURFEL_NAV_DETERMINISM_PROBE + "' '" + out + "' " +
                          std::to_string(threads) + (offset.empty() ? "" : " " + offset);
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd;
  return out;
}

/// Runs of the probe, made once for all tests of this file.
const std::map<std::string, std::string>& runs() {
  static const std::map<std::string, std::string> r = {
      {"one", runProbe("one", 1)}, {"two", runProbe("two", 2)}, {"two_again", runProbe("two_again", 2)}};
  return r;
}

std::vector<std::array<double, 4>> readPath(const std::string& file) {
  std::vector<std::array<double, 4>> states;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::array<double, 4> s{};
    std::istringstream words(line);
    std::string w;
    for (double& v : s) {
      words >> w;
      v = std::strtod(w.c_str(), nullptr);
    }
    states.push_back(s);
  }
  return states;
}

// Where MapStats::build_seconds lies in the saved-map format (src/map/surfel_map_io.cpp): after the magic,
// the version, the 205 bytes of parameters, the origin and two counts.
constexpr std::size_t kBuildSecondsOffset = 8 + 4 + 205 + 24 + 16;

TEST(Determinism, SavedMapFilesAreByteIdenticalWithOneAndTwoThreads) {
  const std::string one = readFile(runs().at("one") + ".surfels"), two = readFile(runs().at("two") + ".surfels"),
                    again = readFile(runs().at("two_again") + ".surfels");
  ASSERT_GT(one.size(), kBuildSecondsOffset + 16);
  ASSERT_EQ(one.size(), two.size());
  ASSERT_EQ(two.size(), again.size());
  // Everything that describes the map is identical; the file also records the build's wall time, which is
  // not a property of the map. Checked first so that a failure below is known to be that field alone.
  const auto without_time = [](std::string b) {
    std::memset(&b[kBuildSecondsOffset], 0, 8);
    std::memset(&b[b.size() - 8], 0, 8);  // the checksum covers the time
    return b;
  };
  EXPECT_TRUE(without_time(one) == without_time(two)) << "the saved maps differ beyond build_seconds";
  EXPECT_TRUE(without_time(two) == without_time(again)) << "the saved maps differ beyond build_seconds";
  // The same cloud and parameters must give the same file: a map can be cached, diffed and checksummed.
  EXPECT_TRUE(one == two) << "saved maps of 1 and 2 threads differ (only in build_seconds at byte "
                          << kBuildSecondsOffset << " and the checksum, if the check above passed)";
  EXPECT_TRUE(two == again) << "two saves of the same build configuration differ";
}

TEST(Determinism, SameSeedGivesTheSamePathsWithOneAndTwoThreads) {
  for (const char* name : kPaths) {
    SCOPED_TRACE(name);
    const std::string a = readFile(runs().at("one") + "." + name + ".path");
    const std::string b = readFile(runs().at("two") + "." + name + ".path");
    const std::string c = readFile(runs().at("two_again") + "." + name + ".path");
    ASSERT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, b) << name << ": 1 vs 2 threads";
    EXPECT_EQ(b, c) << name << ": two runs with 2 threads";
  }
}

TEST(Determinism, UtmOffsetGivesTheSamePathsShifted) {
  // 600 km east, 6600 km north, 120 m up: the map uses a local origin, so critics, samples and motions are
  // those of the scene at the origin, and the seeded planners make the same choices.
  const double dx = 600000.0, dy = 6600000.0, dz = 120.0;
  const std::string far = runProbe("utm", 1, "600000 6600000 120");
  for (const char* name : kPaths) {
    SCOPED_TRACE(name);
    const auto near_path = readPath(runs().at("one") + "." + name + ".path");
    const auto far_path = readPath(far + "." + name + ".path");
    ASSERT_FALSE(near_path.empty());
    ASSERT_EQ(near_path.size(), far_path.size()) << name;
    double worst = 0.0, worst_yaw = 0.0;
    for (std::size_t k = 0; k < near_path.size(); ++k) {
      worst =
          std::max({worst, std::abs(far_path[k][0] - dx - near_path[k][0]),
                    std::abs(far_path[k][1] - dy - near_path[k][1]), std::abs(far_path[k][2] - dz - near_path[k][2])});
      worst_yaw = std::max(worst_yaw, std::abs(std::remainder(far_path[k][3] - near_path[k][3], 2 * M_PI)));
    }
    EXPECT_LT(worst, 1e-4) << name << ": largest position difference " << worst << " m";
    EXPECT_LT(worst_yaw, 1e-6) << name << ": largest heading difference " << worst_yaw << " rad";
  }
}

}  // namespace
