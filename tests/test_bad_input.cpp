// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Every bad input of the map build gives its documented exception with a specific message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <limits>

#include "surfel_nav/io/map_io.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

namespace fs = std::filesystem;

std::string writeFile(const std::string& name, const std::string& content) {
  const fs::path dir = fs::temp_directory_path() / ("surfel_nav_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(BadInput, EmptyCloud) {
  test::expectThrowsWith<CloudError>("empty cloud", [] { SurfelMap::build({}); }, {"empty"});
}

TEST(BadInput, AllPointsNonFinite) {
  test::expectThrowsWith<CloudError>("all points NaN or Inf",
                                     [] {
                                       SurfelMap::build({{kNaN, 0, 0}, {0, kInf, 0}, {1, 1, -kInf}});
                                     },
                                     {"NaN or Inf"});
}

TEST(BadInput, FewerPointsThanAPlaneNeeds) {
  test::expectThrowsWith<CloudError>("two finite points",
                                     [] {
                                       SurfelMap::build({{0, 0, 0}, {1, 0, 0}, {kNaN, 0, 0}});
                                     },
                                     {"at least 3"});
}

TEST(BadInput, CollinearOrIdenticalPoints) {
  std::vector<Eigen::Vector3d> line, same(50, Eigen::Vector3d(3, 4, 5));
  for (int i = 0; i < 100; ++i) line.emplace_back(0.1 * i, 0.05 * i, 0.02 * i);
  test::expectThrowsWith<CloudError>("collinear points", [&] { SurfelMap::build(line); }, {"collinear"});
  test::expectThrowsWith<CloudError>("identical points", [&] { SurfelMap::build(same); }, {"identical"});
}

TEST(BadInput, NonPositiveLengths) {
  const auto pts = test::flatPlane(1.0);
  const std::vector<std::pair<std::string, std::function<void(SurfelMapParams&, double)>>> cases = {
      {"sampling_voxel_m", [](SurfelMapParams& p, double v) { p.sampling_voxel_m = v; }},
      {"neighbor_radius_m", [](SurfelMapParams& p, double v) { p.neighbor_radius_m = v; }},
      {"waffle_step_m", [](SurfelMapParams& p, double v) { p.waffle_step_m = v; }},
      {"volume_thickness_m", [](SurfelMapParams& p, double v) { p.volume_thickness_m = v; }},
      {"ransac_threshold_m", [](SurfelMapParams& p, double v) { p.ransac_threshold_m = v; }},
  };
  for (const auto& [name, set] : cases)
    for (const double v : {0.0, -0.2, kNaN}) {
      SurfelMapParams p;
      set(p, v);
      test::expectThrowsWith<ParameterError>(name + " = " + std::to_string(v), [&] { SurfelMap::build(pts, p); },
                                             {name});
    }
  SurfelMapParams p;
  p.elevation_m = -1.0;
  test::expectThrowsWith<ParameterError>("elevation_m = -1", [&] { SurfelMap::build(pts, p); }, {"elevation_m"});
}

TEST(BadInput, RangeWithMinAboveMax) {
  SurfelMapParams p;
  p.critics.roughness_m = {0.1, 0.05};
  test::expectThrowsWith<ParameterError>("roughness_m range [0.1, 0.05]",
                                         [&] { SurfelMap::build(test::flatPlane(1.0), p); }, {"roughness_m"});
  p = {};
  p.critics.tilt_deg = {30, 10};
  test::expectThrowsWith<ParameterError>("tilt_deg range [30, 10]", [&] { p.validate(); }, {"min 30 > max 10"});
}

TEST(BadInput, WeightsAllZeroOrNegative) {
  CriticParams c;
  c.w_tilt = c.w_roughness = c.w_height_diff = c.w_clearance = 0.0;
  test::expectThrowsWith<ParameterError>("all weights zero", [&] { CostCritics{c}; }, {"all zero"});
  c = {};
  c.w_clearance = -0.1;
  test::expectThrowsWith<ParameterError>("w_clearance = -0.1", [&] { CostCritics{c}; }, {"w_clearance"});
  SurfelMapParams p;
  p.critics = c;
  test::expectThrowsWith<ParameterError>("build with w_clearance = -0.1",
                                         [&] { SurfelMap::build(test::flatPlane(1.0), p); }, {"w_clearance"});
}

TEST(BadInput, MissingUnreadableOrMalformedCloudFiles) {
  test::expectThrowsWith<IoError>("missing .pcd", [] { loadCloud("/nonexistent/cloud.pcd"); }, {"No such file"});
  test::expectThrowsWith<IoError>("missing .ply, buildMapFromFile", [] { buildMapFromFile("/nonexistent/cloud.ply"); },
                                  {"No such file"});
  test::expectThrowsWith<IoError>("a directory", [] { loadCloud(fs::temp_directory_path().string()); }, {"directory"});
  test::expectThrowsWith<IoError>("unknown extension .xyz", [] { loadCloud(writeFile("cloud.xyz", "1 2 3\n")); },
                                  {"extension"});
  test::expectThrowsWith<IoError>("garbage .pcd",
                                  [] { loadCloud(writeFile("garbage.pcd", "this is not a point cloud\n\x01\x02")); },
                                  {"malformed"});
  test::expectThrowsWith<IoError>("garbage .ply", [] { loadCloud(writeFile("garbage.ply", "ply\nformat nonsense\n")); },
                                  {"malformed"});
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000\nDATA binary\n";
  test::expectThrowsWith<IoError>("truncated binary .pcd",
                                  [&] { loadCloud(writeFile("truncated.pcd", header + std::string(100, '\0'))); }, {});
  const std::string no_xyz =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n";
  test::expectThrowsWith<IoError>("a .pcd without x y z", [&] { loadCloud(writeFile("noxyz.pcd", no_xyz)); },
                                  {"no 'x' field"});
}

TEST(BadInput, TruncatedOrHostileCloudFilesNameTheProblem) {
  test::expectThrowsWith<IoError>("empty .pcd", [] { loadCloud(writeFile("empty.pcd", "")); },
                                  {"malformed PCD header"});
  test::expectThrowsWith<IoError>("empty .ply", [] { loadCloud(writeFile("empty.ply", "")); },
                                  {"malformed PLY header"});
  test::expectThrowsWith<IoError>("binary garbage .ply",
                                  [] { loadCloud(writeFile("binary.ply", std::string("\0\xff\x01ply\n", 6))); },
                                  {"malformed"});
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000\nDATA binary\n";
  test::expectThrowsWith<IoError>("truncated binary .pcd (1000 points, 8 held)",
                                  [&] { loadCloud(writeFile("cut.pcd", header + std::string(100, '\0'))); },
                                  {"truncated: header says 1000 points, data holds 8"});
  const std::string ascii = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA ascii\n1 2 3\n1 2 x\n";
  test::expectThrowsWith<IoError>("ascii .pcd with a word", [&] { loadCloud(writeFile("word.pcd", ascii)); },
                                  {"line 7: 'x' is not a number"});
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  test::expectThrowsWith<IoError>("truncated binary .ply",
                                  [&] { loadCloud(writeFile("cut.ply", ply + std::string(20, '\0'))); },
                                  {"truncated: header says 5 vertices, data holds 1"});
  test::expectThrowsWith<IoError>("a .ply claiming 1e14 vertices",
                                  [&] {
                                    loadCloud(writeFile("huge.ply",
                                                        "ply\nformat ascii 1.0\nelement vertex 99999999999999\n"
                                                        "property float x\nproperty float y\nproperty float z\n"
                                                        "end_header\n1 2 3\n"));
                                  },
                                  {"truncated"});
}

TEST(BadInput, BadSavedMaps) {
  test::expectThrowsWith<IoError>("missing map", [] { loadMap("/nonexistent/map.surfels"); }, {"No such file"});
  test::expectThrowsWith<IoError>(
      "not a map", [] { loadMap(writeFile("junk.surfels", "hello world, not a map at all")); }, {"bad magic"});
  const SurfelMap map = SurfelMap::build(test::flatPlane(1.0));
  const std::string path = writeFile("good.surfels", "");
  saveMap(map, path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  test::expectThrowsWith<IoError>(
      "map cut in half", [&] { loadMap(writeFile("cut.surfels", bytes.substr(0, bytes.size() / 2))); }, {"checksum"});
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;
  test::expectThrowsWith<IoError>("map with a flipped byte", [&] { loadMap(writeFile("flip.surfels", flipped)); },
                                  {"checksum"});
}

TEST(BadInput, MemoryLimitIsCheckedUpFront) {
  SurfelMapParams p;
  p.memory_limit_bytes = 1 << 20;  // 1 MiB
  test::expectThrowsWith<CloudError>("over the memory limit", [&] { SurfelMap::build(test::flatPlane(5.0), p); },
                                     {"would need about"});
}

}  // namespace
}  // namespace surfel_nav
