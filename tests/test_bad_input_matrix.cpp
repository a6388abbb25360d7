// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The bad-input matrix: every public entry point of the library walked through the bad inputs of
// issues 2, 3 and 6, each giving its documented exception type with a message that names the problem; and
// "nothing already saved is damaged by a failed call": a failed save or export leaves an existing file byte
// for byte as it was and no temporary behind, and a map, planner or path in memory is unchanged by a later
// failed call. (The command-line tools' bad inputs are tested by the tools' own tests.)
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "io/checksum.hpp"
#include "surfel_nav/surfel_nav.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

namespace fs = std::filesystem;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

fs::path scratchDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("surfel_nav_matrix_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string scratch(const std::string& name) { return (scratchDir() / name).string(); }

std::string writeFile(const std::string& name, const std::string& bytes) {
  const std::string path = scratch(name);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return path;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// No temporary file of an atomic write is left in `dir`.
void expectNoTemporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << "left behind: " << entry.path();
}

const std::vector<Eigen::Vector3d>& smallPlane() {
  static const std::vector<Eigen::Vector3d> pts = test::flatPlane(1.5, 0.05, 0.003);
  return pts;
}

const SurfelMap& smallMap() {
  static const SurfelMap map = SurfelMap::build(smallPlane());
  return map;
}

// ---- SurfelMap::build and buildSurfelMap: clouds ------------------------------------------------------------

TEST(BadInputMatrix, BuildRefusesCloudsThatCannotGiveAMap) {
  std::vector<Eigen::Vector3d> line, same(40, Eigen::Vector3d(600000.5, 6600000.5, 10.0));
  for (int i = 0; i < 60; ++i) line.emplace_back(0.1 * i, -0.05 * i, 0.01 * i);
  std::vector<Eigen::Vector3d> nonfinite = {{kNaN, 0, 0}, {0, kInf, 0}, {0, 0, -kInf}, {kNaN, kNaN, kNaN}};
  std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}, {kNaN, 1, 0}, {1, kInf, 0}};
  test::expectThrowsWith<CloudError>("empty", [] { SurfelMap::build({}); }, {"empty"});
  test::expectThrowsWith<CloudError>("all NaN/Inf", [&] { SurfelMap::build(nonfinite); },
                                     {"all 4 points", "NaN or Inf"});
  test::expectThrowsWith<CloudError>("two finite", [&] { SurfelMap::build(two); }, {"2 finite point", "at least 3"});
  test::expectThrowsWith<CloudError>("collinear", [&] { SurfelMap::build(line); }, {"collinear"});
  test::expectThrowsWith<CloudError>("identical (UTM)", [&] { SurfelMap::build(same); }, {"identical"});
  // Preprocessing that leaves fewer than 3 points says so too.
  SurfelMapParams voxel;
  voxel.preprocess.voxel_leaf_m = 100.0;
  test::expectThrowsWith<CloudError>("voxel leaf swallows the cloud", [&] { SurfelMap::build(smallPlane(), voxel); },
                                     {"after preprocessing", "at least 3"});
}

TEST(BadInputMatrix, PclAdapterRefusesNullAndEmptyClouds) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr null_ptr;
  pcl::PointCloud<pcl::PointXYZ>::ConstPtr null_const;
  test::expectThrowsWith<CloudError>("null Ptr", [&] { buildSurfelMap<pcl::PointXYZ>(null_ptr); }, {"null"});
  test::expectThrowsWith<CloudError>("null ConstPtr", [&] { buildSurfelMap<pcl::PointXYZ>(null_const); }, {"null"});
  const pcl::PointCloud<pcl::PointXYZI> empty;
  test::expectThrowsWith<CloudError>("empty PCL cloud", [&] { buildSurfelMap(empty); }, {"empty"});
  pcl::PointCloud<pcl::PointXYZRGB> nan_cloud;
  pcl::PointXYZRGB p;
  p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  nan_cloud.push_back(p);
  test::expectThrowsWith<CloudError>("NaN PCL cloud", [&] { buildSurfelMap(nan_cloud); }, {"NaN or Inf"});
}

TEST(BadInputMatrix, MemoryLimitIsRefusedUpFrontSayingHowMuch) {
  SurfelMapParams p;
  p.memory_limit_bytes = 64 << 10;  // 64 KiB
  test::expectThrowsWith<CloudError>("memory limit", [&] { SurfelMap::build(smallPlane(), p); },
                                     {"would need about", "MiB", "memory_limit_bytes"});
}

// ---- parameters ---------------------------------------------------------------------------------------------

struct ParamCase {
  std::string name;  ///< what the message must name
  std::function<void(SurfelMapParams&)> set;
};

std::vector<ParamCase> badMapParams() {
  std::vector<ParamCase> cases;
  const auto lengths = [&](const std::string& name, std::function<double&(SurfelMapParams&)> ref, bool zero_ok) {
    for (const double v : {-0.2, kNaN, kInf, -kInf, 2e5, 1e300})  // 2e5, 1e300: beyond the 100 km map extent
      cases.push_back({name, [ref, v](SurfelMapParams& p) { ref(p) = v; }});
    if (!zero_ok) cases.push_back({name, [ref](SurfelMapParams& p) { ref(p) = 0.0; }});
  };
  lengths(
      "sampling_voxel_m", [](SurfelMapParams& p) -> double& { return p.sampling_voxel_m; }, false);
  lengths(
      "neighbor_radius_m", [](SurfelMapParams& p) -> double& { return p.neighbor_radius_m; }, false);
  lengths(
      "waffle_step_m", [](SurfelMapParams& p) -> double& { return p.waffle_step_m; }, false);
  lengths(
      "volume_thickness_m", [](SurfelMapParams& p) -> double& { return p.volume_thickness_m; }, false);
  lengths(
      "ransac_threshold_m", [](SurfelMapParams& p) -> double& { return p.ransac_threshold_m; }, false);
  lengths(
      "elevation_m", [](SurfelMapParams& p) -> double& { return p.elevation_m; }, true);
  lengths(
      "voxel_leaf_m", [](SurfelMapParams& p) -> double& { return p.preprocess.voxel_leaf_m; }, true);
  cases.push_back({"disc_radius_m", [](SurfelMapParams& p) { p.disc_radius_m = kNaN; }});
  cases.push_back({"surface_reach_m", [](SurfelMapParams& p) { p.surface_reach_m = kInf; }});
  cases.push_back({"surface_reach_m", [](SurfelMapParams& p) { p.surface_reach_m = 1e300; }});  // an inf float cell
  cases.push_back({"disc_radius_m", [](SurfelMapParams& p) { p.disc_radius_m = 1e300; }});
  cases.push_back({"min_neighbors", [](SurfelMapParams& p) { p.min_neighbors = 2; }});
  cases.push_back({"ransac_max_iterations", [](SurfelMapParams& p) { p.ransac_max_iterations = 0; }});
  for (const double c : {0.0, 1.0, -0.5, kNaN})
    cases.push_back({"ransac_confidence", [c](SurfelMapParams& p) { p.ransac_confidence = c; }});
  cases.push_back({"num_threads", [](SurfelMapParams& p) { p.num_threads = -1; }});
  cases.push_back({"sor_k", [](SurfelMapParams& p) { p.preprocess.sor_k = -3; }});
  cases.push_back({"sor_stddev", [](SurfelMapParams& p) {
                     p.preprocess.sor_k = 8;
                     p.preprocess.sor_stddev = 0.0;
                   }});
  // Critic ranges (min > max, non-finite) and weights (negative, NaN, all zero), M.
  const std::vector<std::pair<std::string, CriticRange CriticParams::*>> ranges = {
      {"tilt_deg", &CriticParams::tilt_deg},
      {"roughness_m", &CriticParams::roughness_m},
      {"height_diff_m", &CriticParams::height_diff_m},
      {"clearance_m", &CriticParams::clearance_m}};
  for (const auto& [name, member] : ranges) {
    const auto m = member;
    cases.push_back({name, [m](SurfelMapParams& p) { p.critics.*m = {0.5, 0.1}; }});
    cases.push_back({name, [m](SurfelMapParams& p) { p.critics.*m = {0.0, kInf}; }});
    cases.push_back({name, [m](SurfelMapParams& p) { p.critics.*m = {kNaN, 1.0}; }});
  }
  const std::vector<std::pair<std::string, double CriticParams::*>> weights = {
      {"w_tilt", &CriticParams::w_tilt},
      {"w_roughness", &CriticParams::w_roughness},
      {"w_height_diff", &CriticParams::w_height_diff},
      {"w_clearance", &CriticParams::w_clearance}};
  for (const auto& [name, member] : weights) {
    const auto m = member;
    cases.push_back({name, [m](SurfelMapParams& p) { p.critics.*m = -0.1; }});
    cases.push_back({name, [m](SurfelMapParams& p) { p.critics.*m = kNaN; }});
  }
  cases.push_back({"all zero", [](SurfelMapParams& p) {
                     p.critics.w_tilt = p.critics.w_roughness = p.critics.w_height_diff = p.critics.w_clearance = 0.0;
                   }});
  cases.push_back({"max_cost", [](SurfelMapParams& p) { p.critics.max_cost = 0.0; }});
  cases.push_back({"max_cost", [](SurfelMapParams& p) { p.critics.max_cost = kNaN; }});
  return cases;
}

TEST(BadInputMatrix, EveryBadMapParameterIsNamedByEveryEntryPoint) {
  const std::string cloud = scratch("params_cloud.ply");
  saveCloud(cloud, smallPlane());
  pcl::PointCloud<pcl::PointXYZ> pcl_cloud;
  for (const auto& q : smallPlane()) pcl_cloud.push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  for (const ParamCase& c : badMapParams()) {
    SurfelMapParams p;
    c.set(p);
    test::expectThrowsWith<ParameterError>("validate: " + c.name, [&] { p.validate(); }, {c.name});
    test::expectThrowsWith<ParameterError>("build: " + c.name, [&] { SurfelMap::build(smallPlane(), p); }, {c.name});
    test::expectThrowsWith<ParameterError>("fromFile: " + c.name, [&] { buildMapFromFile(cloud, p); }, {c.name});
    // Parameters are checked before the file is read: a bad parameter wins over a missing file.
    test::expectThrowsWith<ParameterError>("fromFile, missing file: " + c.name,
                                           [&] { buildMapFromFile("/nonexistent/cloud.pcd", p); }, {c.name});
    test::expectThrowsWith<ParameterError>("buildSurfelMap: " + c.name, [&] { buildSurfelMap(pcl_cloud, p); },
                                           {c.name});
  }
}

TEST(BadInputMatrix, CostCriticsRefusesBadRangesAndWeights) {
  for (const ParamCase& c : badMapParams()) {
    SurfelMapParams p;
    c.set(p);
    bool critic_case = false;
    for (const char* k : {"tilt_deg", "roughness_m", "height_diff_m", "clearance_m", "w_", "all zero", "max_cost"})
      critic_case |= c.name.find(k) != std::string::npos;
    if (!critic_case) continue;
    test::expectThrowsWith<ParameterError>("CostCritics: " + c.name, [&] { CostCritics{p.critics}; }, {c.name});
  }
  CriticParams ok;
  EXPECT_NO_THROW(CostCritics{ok});
  ok.tilt_deg = {10.0, 10.0};  // an empty-width range is allowed (a critic that must be exactly 10)
  EXPECT_NO_THROW(CostCritics{ok});
}

// ---- files: loadCloud, fromFile, saveCloud ------------------------------------------------------------------

TEST(BadInputMatrix, CloudFilesThatCannotBeReadNameFileAndReason) {
  const std::string dir = scratch("a_directory.pcd");
  fs::create_directories(dir);
  const std::string pcd_head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  struct Case {
    std::string what, path;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"missing", "/nonexistent/dir/cloud.pcd", {"/nonexistent/dir/cloud.pcd", "No such file"}},
      {"directory", dir, {dir, "directory"}},
      {"extension", writeFile("cloud.xyz", "1 2 3\n"), {"cloud.xyz", "unknown extension", ".pcd or .ply"}},
      {"no extension", writeFile("cloud", "1 2 3\n"), {"unknown extension"}},
      {"empty pcd", writeFile("empty.pcd", ""), {"empty.pcd", "malformed PCD header"}},
      {"empty ply", writeFile("empty.ply", ""), {"empty.ply", "malformed PLY header"}},
      {"garbage pcd",
       writeFile("garbage.pcd", std::string("\x7f"
                                            "ELF\x02\x01\x01\0\0",
                                            9)),
       {"malformed PCD header"}},
      {"unknown keyword", writeFile("kw.pcd", "VERSION 0.7\nFOO 1\n"), {"line 2", "unknown keyword 'FOO'"}},
      {"no data line", writeFile("nodata.pcd", pcd_head + "WIDTH 1\nPOINTS 1\n"), {"no DATA line"}},
      {"bad encoding", writeFile("enc.pcd", pcd_head + "WIDTH 1\nDATA zip\n"), {"DATA must be"}},
      {"truncated binary",
       writeFile("cut.pcd", pcd_head + "WIDTH 100\nPOINTS 100\nDATA binary\n" + std::string(30, '\0')),
       {"truncated", "100 points", "holds 2"}},
      {"ascii word",
       writeFile("word.pcd", pcd_head + "POINTS 2\nDATA ascii\n1 2 3\n1 2 zz\n"),
       {"line 9", "'zz' is not a number"}},
      {"no x field",
       writeFile("noxyz.pcd", "FIELDS a y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2 3\n"),
       {"no 'x' field"}},
      {"integer x",
       writeFile("intx.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE I F F\nPOINTS 1\nDATA ascii\n1 2 3\n"),
       {"'x' is not float"}},
      {"width x height", writeFile("wh.pcd", pcd_head + "WIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n"), {"POINTS is 3"}},
      {"ply no format",
       writeFile("nofmt.ply", "ply\nelement vertex 1\nproperty float x\nend_header\n"),
       {"no format line"}},
      {"ply bad format", writeFile("fmt.ply", "ply\nformat nonsense 1.0\n"), {"unknown format 'nonsense'"}},
      {"ply no vertex",
       writeFile("nov.ply", "ply\nformat ascii 1.0\nelement face 0\nend_header\n"),
       {"no 'vertex' element"}},
      {"ply no z",
       writeFile("noz.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                 "end_header\n1 2\n"),
       {"no 'z' property"}},
      {"ply truncated",
       writeFile("cut.ply",
                 "ply\nformat binary_little_endian 1.0\nelement vertex 9\nproperty float x\n"
                 "property float y\nproperty float z\nend_header\n" +
                     std::string(24, '\0')),
       {"truncated", "9 vertices", "holds 2"}},
      {"ply huge count",
       writeFile("huge.ply",
                 "ply\nformat ascii 1.0\nelement vertex 18446744073709551615\n"
                 "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n"),
       {"truncated"}},
  };
  for (const Case& c : cases) {
    test::expectThrowsWith<IoError>(
        "loadCloud " + c.what, [&] { loadCloud(c.path); }, c.needles);
    test::expectThrowsWith<IoError>("fromFile " + c.what, [&] { buildMapFromFile(c.path); }, {});
  }
}

TEST(BadInputMatrix, SaveCloudRefusesBadTargets) {
  test::expectThrowsWith<IoError>("extension", [] { saveCloud(scratch("out.xyz"), smallPlane()); },
                                  {"out.xyz", ".pcd or .ply"});
  test::expectThrowsWith<IoError>("empty path", [] { saveCloud("", smallPlane()); }, {"extension"});
  test::expectThrowsWith<IoError>("no such directory", [] { saveCloud("/nonexistent/dir/out.ply", smallPlane()); },
                                  {"/nonexistent/dir/out.ply"});
  const std::string dir = scratch("is_a_dir.ply");
  fs::create_directories(dir);
  test::expectThrowsWith<IoError>("target is a directory", [&] { saveCloud(dir, smallPlane()); }, {dir});
  expectNoTemporaries(scratchDir());
}

// ---- saved maps: load, save, exportCostCloud ----------------------------------------------------------------

/// A saved map edited at `offset` with a valid checksum again: a hostile or foreign file, not a damaged one.
std::string forged(std::string bytes, std::size_t offset, const void* value, std::size_t n) {
  std::memcpy(&bytes[offset], value, n);
  const std::uint64_t h = detail::xxh64(bytes.data(), bytes.size() - 8);  // format version 3's checksum
  std::memcpy(&bytes[bytes.size() - 8], &h, 8);
  return bytes;
}

// Byte offsets in the saved-map format (src/map/surfel_map_io.cpp): magic 8, version u32, then the
// parameters (222 bytes: d_s is the 4th value, at 32), origin (24), stats (32), surfel count, surfels of 65
// bytes, point count, points of 12 bytes, checksum.
constexpr std::size_t kVersionOffset = 8;
constexpr std::size_t kSamplingVoxelOffset = 32;
constexpr std::size_t kSurfelCountOffset = 12 + 222 + 24 + 32;
constexpr std::size_t kFirstSurfelOffset = kSurfelCountOffset + 8;
constexpr std::size_t kSurfelBytes = 65;
constexpr std::size_t kNormalOffset = kFirstSurfelOffset + 24;  // then tilt, roughness, hd, gc, cost (floats)

TEST(BadInputMatrix, SavedMapsThatCannotBeLoadedSayWhy) {
  const std::string good = scratch("good.surfels");
  saveMap(smallMap(), good);
  const std::string bytes = readFile(good);
  ASSERT_GT(bytes.size(), kFirstSurfelOffset + kSurfelBytes);
  ASSERT_EQ(loadMap(good).size(), smallMap().size());
  const std::uint32_t version = 99;
  const double bad_ds = -0.2, nan = kNaN, far = 1e300;
  const float two_up[3] = {0.f, 0.f, 2.f}, down[3] = {0.f, 0.f, -1.f}, minus_one = -1.f, cost_1000 = 1000.f;
  const std::uint64_t too_many = std::uint64_t{1} << 40;
  const std::uint8_t unknown_flag = 0x40;
  std::string trailing = bytes;
  trailing.insert(trailing.size() - 8, "xyz");
  trailing = forged(trailing, 0, "S", 1);  // re-checksums the longer file
  struct Case {
    std::string what, path;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"missing", "/nonexistent/map.surfels", {"/nonexistent/map.surfels", "No such file"}},
      {"empty", writeFile("empty.surfels", ""), {"bad magic"}},
      {"a cloud", writeFile("cloud.surfels", "ply\nformat ascii 1.0\n"), {"bad magic"}},
      {"truncated", writeFile("cut.surfels", bytes.substr(0, bytes.size() - 100)), {"checksum"}},
      {"a flipped byte",
       writeFile("flip.surfels",
                 [&] {
                   std::string b = bytes;
                   b[kFirstSurfelOffset + 3] ^= 0x10;
                   return b;
                 }()),
       {"checksum"}},
      {"another version", writeFile("v99.surfels", forged(bytes, kVersionOffset, &version, 4)), {"version 99"}},
      {"invalid parameters",
       writeFile("ds.surfels", forged(bytes, kSamplingVoxelOffset, &bad_ds, 8)),
       {"invalid parameters", "sampling_voxel_m"}},
      {"surfel count beyond the file",
       writeFile("count.surfels", forged(bytes, kSurfelCountOffset, &too_many, 8)),
       {"surfel count exceeds the file size"}},
      {"NaN surfel centre",
       writeFile("nan.surfels", forged(bytes, kFirstSurfelOffset, &nan, 8)),
       {"non-finite surfel"}},
      {"negative headroom",
       writeFile("headroom.surfels", forged(bytes, kFirstSurfelOffset + 61, &minus_one, 4)),
       {"headroom"}},
      {"unknown critic flag",
       writeFile("flags.surfels", forged(bytes, kFirstSurfelOffset + 60, &unknown_flag, 1)),
       {"unknown surfel critic flags"}},
      // Finite but impossible surfels (what a built map never holds): a query on them would be meaningless.
      {"surfel centre 1e300 m away",
       writeFile("far.surfels", forged(bytes, kFirstSurfelOffset, &far, 8)),
       {"outside the map's local frame"}},
      {"normal of length 2", writeFile("n2.surfels", forged(bytes, kNormalOffset, &two_up, 12)), {"normal"}},
      {"normal pointing down", writeFile("ndown.surfels", forged(bytes, kNormalOffset, &down, 12)), {"normal"}},
      {"negative tilt", writeFile("tilt.surfels", forged(bytes, kNormalOffset + 12, &minus_one, 4)), {"critic"}},
      {"cost above M", writeFile("cost.surfels", forged(bytes, kNormalOffset + 28, &cost_1000, 4)), {"cost"}},
      {"trailing bytes", writeFile("trailing.surfels", trailing), {"trailing bytes"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> needles = c.needles;
    needles.push_back(c.path);
    test::expectThrowsWith<IoError>(
        c.what, [&] { loadMap(c.path); }, needles);
  }
}

TEST(BadInputMatrix, LoadingADirectoryIsAnIoError) {
  // std::ifstream opens a directory on Linux; reading it then throws std::ios_base::failure from
  // basic_filebuf::underflow, which must not escape SurfelMap::load.
  const std::string dir = scratch("dir.surfels");
  fs::create_directories(dir);
  test::expectThrowsWith<IoError>("load a directory", [&] { loadMap(dir); }, {dir});
  test::expectThrowsWith<IoError>("load /proc/self (a directory)", [&] { loadMap("/proc/self"); }, {"/proc/self"});
}

TEST(BadInputMatrix, ForgedMapsWithFarCoordinatesAreAnErrorNotUndefinedBehaviour) {
  // A file with a valid checksum whose surfel centre or cloud point lies 1e20 m from the origin, on the
  // negative side: the grids bin local coordinates into int column indices.
  const std::string good = scratch("far_src.surfels");
  saveMap(smallMap(), good);
  const std::string bytes = readFile(good);
  std::uint64_t ns = 0;
  std::memcpy(&ns, &bytes[kSurfelCountOffset], 8);
  const std::size_t first_point = kFirstSurfelOffset + ns * kSurfelBytes + 8;
  ASSERT_LT(first_point + 12, bytes.size());
  const double far_centre = -1e20;
  const float far_point = -1e20f;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"far surfel centre", writeFile("far_centre.surfels", forged(bytes, kFirstSurfelOffset, &far_centre, 8))},
      {"far cloud point", writeFile("far_point.surfels", forged(bytes, first_point, &far_point, 4))}};
  for (const auto& [what, path] : files) {
    SCOPED_TRACE(what);
    try {
      const SurfelMap map = loadMap(path);
      for (std::size_t i = 0; i < map.size(); ++i) (void)map.occupant(map.elevatedPosition(i));
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

/// Resident memory of this process [bytes] (/proc/self/statm).
std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  statm >> size >> resident;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

TEST(BadInputMatrix, ATinyForgedMapCannotMakeLoadAllocateHundredsOfMegabytes) {
  // A 76 KB file whose first surfel is moved 1.6 km away (valid checksum): the dense grid of surfel columns
  // (d_s = 0.2 m) would span 8000 x 8000 columns, 256 MB, for a map of a few hundred surfels. load() must
  // refuse such a file (IoError) or load it without allocating what the file cannot justify.
  const std::string good = scratch("sparse_src.surfels");
  saveMap(smallMap(), good);
  const std::string bytes = readFile(good);
  const double far_x = smallMap().origin().x() + 1600.0, far_y = smallMap().origin().y() + 1600.0;
  std::string far = forged(bytes, kFirstSurfelOffset, &far_x, 8);
  far = forged(far, kFirstSurfelOffset + 8, &far_y, 8);
  const std::string path = writeFile("sparse.surfels", far);
  ASSERT_LT(far.size(), std::size_t{100000});
  const std::size_t before = residentBytes();
  try {
    const SurfelMap map = loadMap(path);  // kept alive: its grids are what is measured
    const std::size_t held = residentBytes() - std::min(before, residentBytes());
    EXPECT_LT(held, std::size_t{64} << 20) << "a " << far.size() << "-byte map file holds " << (held >> 20) << " MiB";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(BadInputMatrix, MemoryLimitCoversEveryGridOfTheBuild) {
  // The estimate counts the point grid (columns of d_s) and neighbourhood columns (r_s), but the surfel grid
  // has columns of surface_reach_m: a tiny reach needs 10 m / 3 mm squared = 11 M columns (44 MB) here,
  // which a 16 MiB limit must refuse up front.
  SurfelMapParams p;
  p.surface_reach_m = 3e-3;
  p.memory_limit_bytes = std::size_t{16} << 20;
  test::expectThrowsWith<CloudError>("tiny surface reach", [&] { SurfelMap::build(test::flatPlane(5.0, 0.1), p); },
                                     {"would need about", "memory_limit_bytes"});
}

TEST(BadInputMatrix, SaveAndExportRefuseBadTargets) {
  const SurfelMap& map = smallMap();
  test::expectThrowsWith<IoError>("save: empty path", [&] { saveMap(map, ""); }, {"empty file name"});
  test::expectThrowsWith<IoError>("save: no such directory", [&] { saveMap(map, "/nonexistent/dir/m.surfels"); },
                                  {"/nonexistent/dir/m.surfels", "No such file"});
  test::expectThrowsWith<IoError>("save: into /proc", [&] { saveMap(map, "/proc/surfel_nav_test.surfels"); },
                                  {"/proc/surfel_nav_test.surfels"});
  const std::string dir = scratch("target_dir.surfels");
  fs::create_directories(dir);
  test::expectThrowsWith<IoError>("save: target is a directory", [&] { saveMap(map, dir); }, {dir});
  test::expectThrowsWith<IoError>("export: extension", [&] { exportCostCloud(map, scratch("cost.txt")); },
                                  {"cost.txt", ".pcd or .ply"});
  test::expectThrowsWith<IoError>("export: no such directory", [&] { exportCostCloud(map, "/nonexistent/cost.ply"); },
                                  {"/nonexistent/cost.ply"});
  test::expectThrowsWith<IoError>("export: target is a directory",
                                  [&] {
                                    fs::create_directories(scratch("cost_dir.pcd"));
                                    exportCostCloud(map, scratch("cost_dir.pcd"));
                                  },
                                  {"cost_dir.pcd"});
  EXPECT_FALSE(fs::exists("/proc/surfel_nav_test.surfels"));
  expectNoTemporaries(scratchDir());
}

TEST(BadInputMatrix, WriteFileAtomicallyRefusesBadTargetsAndPassesWriterErrorsOn) {
  const auto hello = [](std::ostream& out) { out << "hello"; };
  test::expectThrowsWith<IoError>("empty path", [&] { writeFileAtomically("", hello); }, {"empty file name"});
  test::expectThrowsWith<IoError>("no such directory", [&] { writeFileAtomically("/nonexistent/dir/f.txt", hello); },
                                  {"/nonexistent/dir/f.txt", "No such file"});
  const std::string path = scratch("atomic.txt");
  writeFileAtomically(path, hello);
  EXPECT_EQ(readFile(path), "hello");
  // An exception from the writer propagates unchanged, and the existing file and directory stay clean.
  try {
    writeFileAtomically(path, [](std::ostream& out) {
      out << "half a file";
      throw std::logic_error("writer gave up");
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "writer gave up");
  }
  EXPECT_EQ(readFile(path), "hello");
  expectNoTemporaries(scratchDir());
}

// ---- nothing already saved is damaged -----------------------------------------------------------------------

/// Makes the temporary file of an atomic write to `path` impossible to create, as root too: a directory
/// already stands where the temporary goes (`path` + ".tmp." + pid, see src/map/surfel_map_io.cpp).
class TemporaryBlocked {
public:
  explicit TemporaryBlocked(const std::string& path) : tmp_(path + ".tmp." + std::to_string(::getpid())) {
    fs::create_directories(tmp_ / "occupied");
  }
  ~TemporaryBlocked() { fs::remove_all(tmp_); }

private:
  fs::path tmp_;
};

/// Makes every write past `bytes` fail, as root too (RLIMIT_FSIZE binds root; SIGXFSZ is ignored so write()
/// returns EFBIG): a disk that fills up in the middle of a save.
class DiskFullAfter {
public:
  explicit DiskFullAfter(rlim_t bytes) {
    old_handler_ = ::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit lim = old_;
    lim.rlim_cur = bytes;
    ok_ = ::setrlimit(RLIMIT_FSIZE, &lim) == 0;
  }
  ~DiskFullAfter() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    ::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

private:
  rlimit old_{};
  sighandler_t old_handler_;
  bool ok_ = false;
};

/// Runs `failing` (which must throw IoError) over an existing file and checks the file is byte-identical
/// afterwards and no temporary is left.
void expectFileUntouched(const std::string& what, const std::string& path, const std::function<void()>& failing) {
  SCOPED_TRACE(what);
  const std::string before = readFile(path);
  ASSERT_FALSE(before.empty());
  EXPECT_THROW(failing(), IoError) << what;
  EXPECT_EQ(readFile(path), before) << what << ": the existing file changed";
  expectNoTemporaries(fs::path(path).parent_path());
}

TEST(BadInputMatrix, FailedSaveLeavesTheExistingMapFileByteIdentical) {
  const SurfelMap big = SurfelMap::build(test::flatPlane(3.0, 0.05));
  const std::string path = scratch("kept.surfels");
  saveMap(smallMap(), path);
  const std::string original = readFile(path);
  expectFileUntouched("temporary cannot be created", path, [&] {
    const TemporaryBlocked blocked(path);
    saveMap(big, path);
  });
  expectFileUntouched("disk full in the middle of the write", path, [&] {
    const DiskFullAfter full(4096);
    ASSERT_TRUE(full.ok());
    saveMap(big, path);
  });
  EXPECT_EQ(loadMap(path).size(), smallMap().size());  // still the map saved first, and loadable
  // After the failures a save works and replaces the file whole.
  saveMap(big, path);
  EXPECT_EQ(loadMap(path).size(), big.size());
  EXPECT_NE(readFile(path), original);
}

TEST(BadInputMatrix, FailedExportAndSaveCloudLeaveExistingFilesByteIdentical) {
  const SurfelMap big = SurfelMap::build(test::flatPlane(3.0, 0.05));
  for (const char* ext : {"pcd", "ply"}) {
    const std::string cost = scratch(std::string("kept_cost.") + ext);
    exportCostCloud(smallMap(), cost);
    expectFileUntouched(std::string("export ") + ext + ", temporary blocked", cost, [&] {
      const TemporaryBlocked blocked(cost);
      exportCostCloud(big, cost);
    });
    expectFileUntouched(std::string("export ") + ext + ", disk full", cost, [&] {
      const DiskFullAfter full(2048);
      ASSERT_TRUE(full.ok());
      exportCostCloud(big, cost);
    });
    EXPECT_EQ(loadCloud(cost).size(), smallMap().size());

    const std::string cloud = scratch(std::string("kept_cloud.") + ext);
    saveCloud(cloud, smallPlane());
    const auto bigger = test::flatPlane(3.0, 0.05);
    expectFileUntouched(std::string("saveCloud ") + ext + ", temporary blocked", cloud, [&] {
      const TemporaryBlocked blocked(cloud);
      saveCloud(cloud, bigger);
    });
    expectFileUntouched(std::string("saveCloud ") + ext + ", disk full", cloud, [&] {
      const DiskFullAfter full(4096);
      ASSERT_TRUE(full.ok());
      saveCloud(cloud, bigger);
    });
    EXPECT_EQ(loadCloud(cloud).size(), smallPlane().size());
  }
}

// ---- nothing in memory is damaged ---------------------------------------------------------------------------

std::string savedBytes(const SurfelMap& map, const std::string& name) {
  const std::string path = scratch(name);
  saveMap(map, path);
  return readFile(path);
}

TEST(BadInputMatrix, AMapInMemoryIsUnchangedByFailedCalls) {
  SurfelMap map = SurfelMap::build(smallPlane());
  const SurfelMap copy = map;  // shares the immutable data
  const std::vector<Surfel> surfels = map.surfels();
  const std::string before = savedBytes(map, "mem_before.surfels");
  EXPECT_THROW(saveMap(map, "/nonexistent/dir/x.surfels"), IoError);
  EXPECT_THROW(exportCostCloud(map, scratch("x.txt")), IoError);
  EXPECT_THROW(map = loadMap("/nonexistent/x.surfels"), IoError);
  EXPECT_THROW(map = loadMap(writeFile("junk.surfels", "junk")), IoError);
  EXPECT_THROW(map = SurfelMap::build({}), CloudError);
  SurfelMapParams bad;
  bad.sampling_voxel_m = -1.0;
  EXPECT_THROW(map = SurfelMap::build(smallPlane(), bad), ParameterError);
  EXPECT_THROW(map = buildMapFromFile("/nonexistent/c.pcd"), IoError);
  {
    const TemporaryBlocked blocked(scratch("mem_before.surfels"));
    EXPECT_THROW(saveMap(map, scratch("mem_before.surfels")), IoError);
  }
  ASSERT_EQ(map.size(), surfels.size());
  for (std::size_t i = 0; i < surfels.size(); ++i) {
    ASSERT_EQ(map.surfel(i).center, surfels[i].center) << i;
    ASSERT_EQ(std::memcmp(&map.surfel(i).tilt_deg, &surfels[i].tilt_deg, 5 * sizeof(float)), 0) << i;
    ASSERT_EQ(map.surfel(i).failed, surfels[i].failed) << i;
  }
  EXPECT_EQ(&map.surfels(), &copy.surfels());  // still the same data, not a reloaded one
  EXPECT_EQ(savedBytes(map, "mem_after.surfels"), before);
}

std::shared_ptr<const SurfelMap> groundWithCeiling() {
  // Flat ground 6 m x 6 m and, over x, y in [-1, 1], a ceiling 0.8 m up: too low for a 1 m tall robot.
  auto pts = test::flatPlane(3.0, 0.05, 0.002);
  const auto ceiling = test::heightField(-1, 1, -1, 1, 0.05, [](double, double) { return 0.8; });
  pts.insert(pts.end(), ceiling.begin(), ceiling.end());
  return std::make_shared<const SurfelMap>(SurfelMap::build(pts));
}

TEST(BadInputMatrix, PlannerConstructionRefusesBadRobotsAndOptions) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto map = std::make_shared<const SurfelMap>(smallMap());
  test::expectThrowsWith<ParameterError>("null map", [] { SurfelPlanner(nullptr, RobotModel{}); }, {"null"});
  test::expectThrowsWith<ParameterError>(
      "empty map", [] { SurfelPlanner(std::make_shared<const SurfelMap>(), RobotModel{}); }, {"empty"});
  struct OptCase {
    std::string name;
    std::function<void(PlannerOptions&)> set;
  };
  const std::vector<OptCase> options = {
      {"unknown planner 'Dijkstra'", [](PlannerOptions& o) { o.planner = "Dijkstra"; }},
      {"known planners", [](PlannerOptions& o) { o.planner = ""; }},
      {"planner.time_s", [](PlannerOptions& o) { o.time_s = -1.0; }},
      {"planner.time_s", [](PlannerOptions& o) { o.time_s = kNaN; }},
      {"planner.time_s", [](PlannerOptions& o) { o.time_s = kInf; }},
      {"snap_tolerance_m", [](PlannerOptions& o) { o.snap_tolerance_m = 0.0; }},
      {"snap_tolerance_m", [](PlannerOptions& o) { o.snap_tolerance_m = kNaN; }},
      {"goal_tolerance_m", [](PlannerOptions& o) { o.goal_tolerance_m = -0.2; }},
      {"goal_tolerance_m", [](PlannerOptions& o) { o.goal_tolerance_m = kInf; }},
      {"cost_weight", [](PlannerOptions& o) { o.cost_weight = -1.0; }},
      {"cost_weight", [](PlannerOptions& o) { o.cost_weight = kNaN; }},
  };
  for (const OptCase& c : options) {
    PlannerOptions o;
    c.set(o);
    test::expectThrowsWith<ParameterError>("options: " + c.name, [&] { SurfelPlanner(map, RobotModel{}, o); },
                                           {c.name});
  }
  struct RobotCase {
    std::string name;
    std::function<void(RobotModel&)> set;
  };
  std::vector<RobotCase> robots;
  for (const double v : {0.0, -1.0, kNaN, kInf}) {
    robots.push_back({"length_m", [v](RobotModel& r) { r.length_m = v; }});
    robots.push_back({"width_m", [v](RobotModel& r) { r.width_m = v; }});
    robots.push_back({"height_m", [v](RobotModel& r) { r.height_m = v; }});
    robots.push_back({"max_step_m", [v](RobotModel& r) { r.max_step_m = v; }});
    robots.push_back({"motion_resolution_m", [v](RobotModel& r) { r.motion_resolution_m = v; }});
    robots.push_back({"turning_radius_m", [v](RobotModel& r) {
                        r.motion_model = MotionModel::Dubins;
                        r.turning_radius_m = v;
                      }});
    robots.push_back({"turning_radius_m", [v](RobotModel& r) {
                        r.motion_model = MotionModel::ReedsShepp;
                        r.turning_radius_m = v;
                      }});
  }
  robots.push_back({"elevation_m", [](RobotModel& r) { r.elevation_m = -0.1; }});
  robots.push_back({"elevation_m", [](RobotModel& r) { r.elevation_m = kNaN; }});
  robots.push_back({"tilt_deg", [](RobotModel& r) { r.critics.tilt_deg = {30, 10}; }});
  robots.push_back({"all zero", [](RobotModel& r) {
                      r.critics.w_tilt = r.critics.w_roughness = r.critics.w_height_diff = r.critics.w_clearance = 0;
                    }});
  robots.push_back({"ground clearance", [](RobotModel& r) {
                      r.check_body = true;
                      r.height_m = 0.1;  // below the 0.2 m clearance
                    }});
  for (const RobotCase& c : robots) {
    RobotModel r;
    c.set(r);
    test::expectThrowsWith<ParameterError>("RobotModel::validate: " + c.name, [&] { r.validate(); }, {c.name});
    test::expectThrowsWith<ParameterError>("SurfelPlanner: " + c.name, [&] { SurfelPlanner(map, r); }, {c.name});
    test::expectThrowsWith<ParameterError>("Traversability: " + c.name, [&] { Traversability(map, r); }, {c.name});
  }
  RobotModel se2;  // an SE2 robot ignores its turning radius
  se2.turning_radius_m = -1.0;
  EXPECT_NO_THROW(se2.validate());
  RobotModel other_de;
  other_de.elevation_m = 0.35;
  test::expectThrowsWith<ParameterError>("d_e differs from the map's", [&] { SurfelPlanner(map, other_de); },
                                         {"elevation", "0.35", "mapParams"});
}

TEST(BadInputMatrix, NamesAreParsedStrictly) {
  test::expectThrowsWith<ParameterError>("motion model", [] { parseMotionModel("car"); },
                                         {"'car'", "se2, dubins, reeds_shepp"});
  test::expectThrowsWith<ParameterError>("motion model, case", [] { parseMotionModel("SE2 "); }, {"'SE2 '"});
  test::expectThrowsWith<ParameterError>("objective", [] { parseObjective("fastest"); },
                                         {"'fastest'", "length, cost, combined"});
  test::expectThrowsWith<ParameterError>("objective, empty", [] { parseObjective(""); }, {"unknown objective"});
  EXPECT_EQ(parseMotionModel(toString(MotionModel::ReedsShepp)), MotionModel::ReedsShepp);
  EXPECT_EQ(parseObjective(toString(ObjectiveKind::Combined)), ObjectiveKind::Combined);
  const auto map = std::make_shared<const SurfelMap>(smallMap());
  SurfelPlanner planner(map, RobotModel{});
  const auto si = planner.simpleSetup()->getSpaceInformation();
  test::expectThrowsWith<ParameterError>("allocatePlanner", [&] { allocatePlanner(si, "RRTsharp"); },
                                         {"unknown planner 'RRTsharp'", "RRTConnect", "PRMstar"});
  for (const std::string& name : plannerNames()) EXPECT_NE(allocatePlanner(si, name), nullptr) << name;
  EXPECT_NE(allocatePlanner(si, "prm*"), nullptr);
  EXPECT_EQ(canonicalPlannerName("rrt*"), "RRTstar");
  EXPECT_EQ(canonicalPlannerName("Lazy_PRM-Star"), "LazyPRMstar");
  EXPECT_EQ(canonicalPlannerName("kpiece"), "KPIECE1");
  EXPECT_EQ(canonicalPlannerName("APS"), "AnytimePathShortening");
  for (const std::string& name : plannerNames()) EXPECT_EQ(canonicalPlannerName(name), name);
  test::expectThrowsWith<ParameterError>("canonicalPlannerName", [] { canonicalPlannerName("A*"); },
                                         {"unknown planner 'A*'", "RRTConnect"});
  test::expectThrowsWith<ParameterError>("scene name", [] { makeScene("moon"); }, {"'moon'", "flat"});
  test::expectThrowsWith<ParameterError>("scene spacing", [] { makeScene("flat", 1, 0.0); }, {"spacing"});
  test::expectThrowsWith<ParameterError>("scene spacing NaN", [] { makeScene("flat", 1, kNaN); }, {"spacing"});
}

TEST(BadInputMatrix, PlanarSpaceRefusesBadTurningRadii) {
  for (const MotionModel m : {MotionModel::Dubins, MotionModel::ReedsShepp})
    for (const double rho : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()})
      test::expectThrowsWith<ParameterError>("makePlanarSpace", [&] { makePlanarSpace(m, rho); },
                                             {"turning radius", toString(m), "finite and > 0"});
  EXPECT_NE(makePlanarSpace(MotionModel::SE2, kNaN), nullptr);  // SE2 has no turning radius to check
}

TEST(BadInputMatrix, SnapAndPlanRefuseImpossibleQueriesSayingWhy) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto map = groundWithCeiling();
  RobotModel tall;
  tall.check_body = true;
  tall.height_m = 1.0;
  PlannerOptions opt;
  opt.time_s = 1.0;
  SurfelPlanner planner(map, tall, opt);
  const Eigen::Vector4d open(2.5, 2.5, 0.2, 0.0), under(0.0, 0.0, 0.2, 0.0);
  EXPECT_NO_THROW(planner.snap(open));
  test::expectThrowsWith<PlanningError>("NaN pose",
                                        [&] {
                                          planner.snap({kNaN, 0, 0, 0}, "start");
                                        },
                                        {"start", "non-finite"});
  test::expectThrowsWith<PlanningError>("Inf yaw",
                                        [&] {
                                          planner.snap({0, 0, 0.2, kInf}, "goal");
                                        },
                                        {"goal", "non-finite"});
  test::expectThrowsWith<PlanningError>("off the map",
                                        [&] {
                                          planner.snap({40, 40, 0, 0}, "start");
                                        },
                                        {"start", "not within 1 m", "nearest traversable surface is", "m away"});
  test::expectThrowsWith<PlanningError>("far above",
                                        [&] {
                                          planner.snap({2.5, 2.5, 25, 0}, "goal");
                                        },
                                        {"goal", "not within"});
  // The ground under the 0.8 m ceiling has no headroom for the 1 m robot: refused with that reason, not moved
  // onto the ceiling's top 0.8 m above (within the 1 m snap tolerance).
  test::expectThrowsWith<PlanningError>("ground under the ceiling", [&] { planner.snap(under, "start"); },
                                        {"start", "cannot use", "non-traversable", "no headroom"});
  test::expectThrowsWith<PlanningError>("plan: start", [&] { planner.plan(under, open); }, {"start"});
  test::expectThrowsWith<PlanningError>("plan: goal", [&] { planner.plan(open, {kNaN, 0, 0, 0}); }, {"goal"});
  // Non-traversable ground: a robot that accepts no tilt at all on a slightly tilted plane.
  const auto slope = std::make_shared<const SurfelMap>(
      SurfelMap::build(test::heightField(-2, 2, -2, 2, 0.05, [](double x, double) { return 0.2 * x; })));
  RobotModel flat_only;
  flat_only.critics.tilt_deg = {0.0, 1.0};
  SurfelPlanner refuses(slope, flat_only, opt);
  test::expectThrowsWith<PlanningError>("non-traversable",
                                        [&] {
                                          refuses.snap({0, 0, 0.2, 0}, "goal");
                                        },
                                        {"goal", "non-traversable", "tilt", "no traversable surface"});
}

TEST(BadInputMatrix, APlannerAndItsPathSurviveFailedQueries) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto map = groundWithCeiling();
  PlannerOptions opt;
  opt.time_s = 2.0;
  SurfelPlanner planner(map, RobotModel{}, opt);
  const Eigen::Vector4d a(-2.5, -2.5, 0.2, 0.0), b(2.5, 2.5, 0.2, 1.0);
  const PlanResult first = planner.plan(a, b);
  ASSERT_TRUE(first.exact) << first.message;
  const PlanResult kept = first;
  EXPECT_THROW(planner.plan({40, 40, 0, 0}, b), PlanningError);
  EXPECT_THROW(planner.plan(a, {kNaN, 0, 0, 0}), PlanningError);
  EXPECT_THROW(planner.snap({0, 0, 50, 0}), PlanningError);
  // The earlier result is a value: untouched. The planner still plans.
  ASSERT_EQ(first.states.size(), kept.states.size());
  for (std::size_t k = 0; k < kept.states.size(); ++k) ASSERT_EQ(first.states[k], kept.states[k]);
  const PlanResult again = planner.plan(a, b);
  EXPECT_TRUE(again.exact) << again.message;
  EXPECT_NEAR((again.states.front().head<3>() - first.states.front().head<3>()).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace surfel_nav
