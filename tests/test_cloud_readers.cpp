// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Our PCD and PLY readers: every encoding and layout they accept, every malformed input they refuse, and
// mutated or truncated files (which must only ever give IoError).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

namespace fs = std::filesystem;

std::string writeFile(const std::string& name, const std::string& content) {
  const fs::path dir = fs::temp_directory_path() / ("surfel_nav_readers_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
  return path;
}

std::vector<Eigen::Vector3d> load(const std::string& name, const std::string& content) {
  return loadCloud(writeFile(name, content));
}

/// loadCloud of `content` throws an IoError whose message contains `needle`, is one line and begins
/// "cannot read '".
void expectIoError(const std::string& name, const std::string& content, const std::string& needle) {
  const std::string msg = test::expectThrowsWith<IoError>(name, [&] { load(name, content); }, {needle});
  if (!msg.empty()) {
    EXPECT_EQ(msg.rfind("cannot read '", 0), 0u) << name << ": " << msg;
  }
}

/// Appends the bytes of `v`, in little-endian order or (`big`) big-endian order.
template <class T>
void put(std::string& s, T v, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof b);
  if (big) std::reverse(b, b + sizeof b);
  s.append(b, sizeof b);
}

/// LZF of `data` with literal runs only (a valid, if poor, LZF stream).
std::string lzfLiterals(const std::string& data) {
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, data.size() - i);
    out += static_cast<char>(n - 1);
    out += data.substr(i, n);
  }
  return out;
}

std::string compressedBlock(const std::string& lzf, std::uint32_t unpacked) {
  std::string s;
  put<std::uint32_t>(s, static_cast<std::uint32_t>(lzf.size()));
  put<std::uint32_t>(s, unpacked);
  return s + lzf;
}

std::string pcdHeader(const std::string& fields, const std::string& size, const std::string& type,
                      const std::string& count, std::size_t n, const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " +
         type + "\nCOUNT " + count + "\nWIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(n) + "\nDATA " + data + "\n";
}

const std::string kXyzHeader = pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 2, "ascii");  // data on line 12

// ---- PCD, accepted ----

TEST(PcdReader, AsciiWithCommentsCrLfExtraFieldsAndNaN) {
  const std::string text =
      "# a comment\r\nVERSION .7\r\nFIELDS x y z rgb normal _ intensity\r\nSIZE 8 4 4 4 4 1 2\r\n"
      "TYPE F F F U F U I\r\nCOUNT 1 1 1 1 3 2 1\r\nWIDTH 3\r\nHEIGHT 1\r\nVIEWPOINT 0 0 0 1 0 0 0\r\n"
      "POINTS 3\r\nDATA ascii\r\n"
      "612345.125 -2.5 3e2 4278190335 0 0 1 0 0 -7\r\n"
      "\r\n"
      "nan nan nan 0 nan nan nan 0 0 0\r\n"
      "+1\t2   3 0 0 0 1 0 0 5 extra tokens\r\n"
      "9 9 9 0 0 0 1 0 0 0\r\n";  // a line past POINTS is ignored
  const auto pts = load("ascii.pcd", text);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[0], Eigen::Vector3d(612345.125, -2.5, 300));
  EXPECT_TRUE(std::isnan(pts[1].x()) && std::isnan(pts[1].y()) && std::isnan(pts[1].z()));
  EXPECT_EQ(pts[2], Eigen::Vector3d(1, 2, 3));
}

TEST(PcdReader, OlderHeadersAndOrganizedClouds) {
  // v0.5 style: COLUMNS, no TYPE (floats by size), no COUNT, no VIEWPOINT.
  auto pts =
      load("v5.pcd", "VERSION .5\nCOLUMNS x y z\nSIZE 4 4 8\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1], Eigen::Vector3d(4, 5, 6));
  // Organized 2 x 2 without POINTS; POINTS without WIDTH.
  pts = load("org.pcd",
             "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nDATA ascii\n1 1 1\n2 2 2\n3 3 3\n4 4 4\n");
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(pts[3], Eigen::Vector3d(4, 4, 4));
  pts = load("nowidth.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n7 8 9\n");
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_TRUE(load("empty.pcd", pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 0, "binary")).empty());
  EXPECT_TRUE(
      load("emptyz.pcd", pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 0, "binary_compressed") + compressedBlock("", 0))
          .empty());
}

/// Binary records of fields: x (F 8), pad (U 1 x 3), y (F 4), rgb (U 4), z (F 4), normal (F 4 x 3).
std::string mixedRecord(double x, float y, float z) {
  std::string r;
  put<double>(r, x);
  r += std::string("\x01\x02\x03", 3);
  put<float>(r, y);
  put<std::uint32_t>(r, 0xdeadbeef);
  put<float>(r, z);
  for (int k = 0; k < 3; ++k) put<float>(r, 0.5f);
  return r;
}
const std::string kMixedFields = "x _ y rgb z normal";
const std::string kMixedSizes = "8 1 4 4 4 4", kMixedTypes = "F U F U F F", kMixedCounts = "1 3 1 1 1 3";

TEST(PcdReader, BinaryWithMixedFieldTypesAndPadding) {
  const std::string data = mixedRecord(612345.0078125, -1.5f, 2.25f) + mixedRecord(-3, 4, 5);
  const auto pts = load("mixed.pcd", pcdHeader(kMixedFields, kMixedSizes, kMixedTypes, kMixedCounts, 2, "binary") +
                                         data + "trailing bytes are ignored");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0], Eigen::Vector3d(612345.0078125, -1.5, 2.25));
  EXPECT_EQ(pts[1], Eigen::Vector3d(-3, 4, 5));
}

TEST(PcdReader, BinaryCompressedIsStoredFieldByField) {
  // Field by field (SoA): all x, then all pad, all y, all rgb, all z, all normals.
  const std::string r0 = mixedRecord(1.5, 2.5f, 3.5f), r1 = mixedRecord(-4, -5, -6);
  const std::size_t offsets[] = {0, 8, 11, 15, 19, 23, 35};
  std::string soa;
  for (int f = 0; f < 6; ++f)
    for (const std::string* r : {&r0, &r1}) soa += r->substr(offsets[f], offsets[f + 1] - offsets[f]);
  const std::string header = pcdHeader(kMixedFields, kMixedSizes, kMixedTypes, kMixedCounts, 2, "binary_compressed");
  const auto pts = load("soa.pcd", header + compressedBlock(lzfLiterals(soa), 70));
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0], Eigen::Vector3d(1.5, 2.5, 3.5));
  EXPECT_EQ(pts[1], Eigen::Vector3d(-4, -5, -6));
}

TEST(PcdReader, LzfBackReferences) {
  // 4 points (1, 2, 3): per field a 4-byte literal then back references (long, then short + short).
  const auto literal = [](float v) {
    std::string s(1, '\x03');
    put<float>(s, v);
    return s;
  };
  const std::string lzf = literal(1) + std::string("\xE0\x03\x03", 3) +      // long: length 7 + 3 + 2 = 12, back 4
                          literal(2) + std::string("\xC0\x03\x40\x03", 4) +  // 8 bytes, then 4 bytes
                          literal(3) + std::string("\xE0\x03\x03", 3);
  const auto pts =
      load("lzf.pcd", pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 4, "binary_compressed") + compressedBlock(lzf, 48));
  ASSERT_EQ(pts.size(), 4u);
  for (const auto& p : pts) EXPECT_EQ(p, Eigen::Vector3d(1, 2, 3));
}

// ---- PCD, refused ----

TEST(PcdReader, MalformedHeaders) {
  const std::string body = "\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "malformed PCD header: no DATA line"},
      {"this is not a point cloud\n\x01\x02", "line 1: unknown keyword 'this'"},
      {"\x89PNG\r\n\x1a\n", "malformed"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n", "no DATA line"},
      {"SIZE 4 4 4\nTYPE F F F" + body, "no FIELDS"},
      {"FIELDS x y z\nTYPE F F F" + body, "no SIZE"},
      {"FIELDS x y z\nSIZE 4 4\nTYPE F F F" + body, "SIZE has 2 entries but FIELDS has 3"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F" + body, "TYPE has 2 entries"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1 1" + body, "COUNT has 4 entries"},
      {"FIELDS x y z\nSIZE 4 4 2\nTYPE F F F" + body, "F needs 4 or 8"},
      {"FIELDS x y z i\nSIZE 4 4 4 3\nTYPE F F F I\nCOUNT 1 1 1 1" + body, "I and U need 1, 2, 4 or 8"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F D" + body, "TYPE 'D'"},
      {"FIELDS x y z\nSIZE 4 4 -4\nTYPE F F F" + body, "SIZE '-4'"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 0 1" + body, "COUNT '0'"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 99999999999999999999" + body, "COUNT"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 4611686018427387904" + body, "overflows"},
      {"FIELDS x y z\nSIZE 1 1 1\nTYPE U U U" + body, "not float or double"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 10\nHEIGHT 2\nPOINTS 21\nDATA ascii\n", "POINTS is 21"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 9223372036854775808\nHEIGHT 4\nDATA binary\n", "overflows"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -1\nDATA binary\n", "WIDTH needs one non-negative integer"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nHEIGHT 1\nDATA binary\n", "no WIDTH or POINTS"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nWIDTH 1\nDATA binary\n", "line 5: 'WIDTH' appears twice"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA lzma\n", "DATA must be ascii, binary or binary_compressed"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA\n", "DATA must be"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nVIEWPOINT 0 0 0\nDATA ascii\n", "VIEWPOINT needs 7"},
      {"VERSION 0.9\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F" + body, "unsupported PCD version '0.9'"},
      {"VERSION\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F" + body, "VERSION needs one number"},
      {"FIELDS x y x\nSIZE 4 4 4\nTYPE F F F" + body, "field 'x' appears twice"},
      {"FIELDS a b c\nSIZE 4 4 4\nTYPE F F F" + body, "no 'x' field (a cloud needs x, y, z)"},
      {"FIELDS x b c\nSIZE 4 4 4\nTYPE F F F" + body, "no 'y' field"},
      {"FIELDS x y c\nSIZE 4 4 4\nTYPE F F F" + body, "no 'z' field"},
      {"FIELDS\nSIZE\nTYPE" + body, "no FIELDS line"},
      {"FIELDS x y z\nSIZE 4 4 4" + body, "no TYPE line"},  // fine: SIZE 4 means float
  };
  for (const auto& [text, needle] : cases) {
    if (needle == "no TYPE line") {
      EXPECT_EQ(load("notype.pcd", text).size(), 1u);
      expectIoError("notype2.pcd", "FIELDS x y z\nSIZE 4 4 2" + body, "no TYPE line");
      continue;
    }
    expectIoError("bad.pcd", text, needle);
  }
}

TEST(PcdReader, TruncatedOrBadData) {
  const std::string binary = pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 1000, "binary");
  expectIoError("cut.pcd", binary + std::string(100, '\0'), "truncated: header says 1000 points, data holds 8");
  expectIoError("cut0.pcd", binary, "data holds 0");
  expectIoError("huge.pcd", "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nPOINTS 1000000000000000000\nDATA binary\n",
                "truncated: header says 1000000000000000000 points");
  // ascii: the data's first line is line 12
  expectIoError("few.pcd", kXyzHeader + "1 2 3\n4 5\n", "line 13 has 2 values, the fields need 3");
  expectIoError("nan.pcd", kXyzHeader + "1 2 three\n", "line 12: 'three' is not a number");
  expectIoError("hex.pcd", kXyzHeader + "1 2 0x10\n", "'0x10' is not a number");
  expectIoError("bin.pcd", kXyzHeader + "1 2 \x01\xff\n", "line 12: '?\?' is not a number");
  expectIoError("short.pcd", kXyzHeader + "1 2 3\n", "truncated: header says 2 points, data holds 1");
  expectIoError("hugea.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1000000000000000000\nDATA ascii\n1 2 3\n",
                "data holds 1");
  // binary_compressed
  const std::string z = pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 2, "binary_compressed");
  const std::string soa = lzfLiterals(std::string(24, '\0'));
  EXPECT_EQ(load("ok.pcd", z + compressedBlock(soa, 24)).size(), 2u);
  expectIoError("z1.pcd", z + std::string("\x05\0\0", 3), "truncated: binary_compressed data lacks its two sizes");
  expectIoError("z2.pcd", z + compressedBlock(soa, 25), "uncompressed size 25 is not 2 points of 12 bytes");
  expectIoError("z3.pcd", z + compressedBlock(soa, 24).substr(0, 20),
                "truncated: compressed data of 25 bytes, the file holds 12");
  expectIoError("z4.pcd", z + compressedBlock(soa.substr(0, 20), 24), "corrupt LZF stream");
  expectIoError("z5.pcd", z + compressedBlock(std::string("\x40\x00", 2) + soa, 24), "corrupt LZF stream");
  expectIoError("z6.pcd", z + compressedBlock(soa + std::string("\x00\x01", 2), 24), "corrupt LZF stream");
  expectIoError("z7.pcd", z + compressedBlock(std::string("\xE0", 1), 24), "corrupt LZF stream");
  const std::string big = pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 100000000, "binary_compressed");
  expectIoError("z8.pcd", big + compressedBlock(std::string("\x00\x01", 2), 1200000000),
                "2 compressed bytes cannot expand");
  const std::string over = "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1000000000000000000\nDATA binary_compressed\n";
  expectIoError("z9.pcd", over + compressedBlock("", 0), "uncompressed size 0 is not");
}

// ---- PLY ----

const std::string kPlyAscii =
    "ply\nformat ascii 1.0\ncomment made by hand\nobj_info nothing\nelement face 2\n"
    "property list uchar int vertex_indices\nelement empty 1000000000000000000\n"
    "element vertex 3\nproperty float x\nproperty uchar red\nproperty list ushort float extra\n"
    "property double y\nproperty float z\nelement after 1\nproperty float w\nend_header\n"
    "3 0 1 2\n4 0 1 2 3\n"
    "1.5 255 2 0.5 0.25 -2 1e3\n"
    "nan 0 0 nan inf\n"
    "612345.125 7 1 9 6612345.5\n"
    "80\n"
    "garbage after the vertices is never read \x01\x02";

TEST(PlyReader, AsciiWithListsAndElementsAroundTheVertices) {
  const auto pts = load("a.ply", kPlyAscii);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[0], Eigen::Vector3d(1.5, -2, 1000));
  EXPECT_TRUE(std::isnan(pts[1].x()) && std::isnan(pts[1].y()) && std::isinf(pts[1].z()));
  EXPECT_EQ(pts[2], Eigen::Vector3d(612345.125, 6612345.5, 80));
}

/// Binary PLY: 2 faces (list), then 3 vertices (int16 x, list, float y, uint8 pad, double z).
std::string binaryPly(bool big, std::uint64_t vertices = 3) {
  std::string s = std::string("ply\r\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\r\nelement face 2\r\nproperty list uint8 int32 idx\r\nelement vertex " +
                  std::to_string(vertices) +
                  "\r\nproperty int16 x\r\nproperty list char short l\r\nproperty float32 y\r\nproperty uint8 p\r\n"
                  "property float64 z\r\nend_header\r\n";
  for (int f = 0; f < 2; ++f) {
    put<std::uint8_t>(s, 3, big);
    for (int k = 0; k < 3; ++k) put<std::int32_t>(s, k, big);
  }
  for (int v = 0; v < 3; ++v) {
    put<std::int16_t>(s, static_cast<std::int16_t>(-100 * v), big);
    put<std::int8_t>(s, static_cast<std::int8_t>(v), big);
    for (int k = 0; k < v; ++k) put<std::int16_t>(s, 7, big);
    put<float>(s, 0.5f * v, big);
    put<std::uint8_t>(s, 9, big);
    put<double>(s, 612345.25 + v, big);
  }
  return s;
}

TEST(PlyReader, BinaryOfBothByteOrdersWithListsAndIntegerCoordinates) {
  for (const bool big : {false, true}) {
    const auto pts = load(big ? "be.ply" : "le.ply", binaryPly(big));
    ASSERT_EQ(pts.size(), 3u);
    for (int v = 0; v < 3; ++v) EXPECT_EQ(pts[v], Eigen::Vector3d(-100 * v, 0.5 * v, 612345.25 + v)) << big;
  }
  // Fixed-size vertices (the fast path), big-endian, with an element of no property before them.
  std::string s =
      "ply\nformat binary_big_endian 1.0\nelement nothing 99999999999\nelement vertex 2\n"
      "property double x\nproperty uint y\nproperty float z\nend_header\n";
  for (int v = 0; v < 2; ++v) {
    put<double>(s, 1.25 + v, true);
    put<std::uint32_t>(s, 4000000000u, true);
    put<float>(s, -3.5f, true);
  }
  const auto pts = load("fixed.ply", s);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1], Eigen::Vector3d(2.25, 4e9, -3.5));
}

TEST(PlyReader, MalformedHeaders) {
  const std::string v = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "malformed PLY header: the file does not start with a 'ply' line"},
      {"plyformat ascii 1.0\n", "does not start with a 'ply' line"},
      {"ply\nformat nonsense\n", "malformed PLY header: line 2: format needs an encoding and a version"},
      {"ply\nformat ascii 2.0\n" + v + "end_header\n", "unsupported version '2.0'"},
      {"ply\nformat utf8 1.0\n" + v + "end_header\n", "unknown format 'utf8'"},
      {"ply\nformat ascii 1.0\n" + v, "no end_header line"},
      {"ply\n" + v + "format ascii 1.0\nend_header\n", "line 6: format after an element"},
      {"ply\n" + v.substr(17) + "end_header\n", "property before any element"},
      {"ply\nelement vertex 1\nend_header\n", "no format line"},
      {"ply\nend_header\n", "no format line"},
      {"ply\nformat ascii 1.0\nformat ascii 1.0\nend_header\n", "a second format line"},
      {"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "element needs a name and a non-negative count"},
      {"ply\nformat ascii 1.0\nelement vertex 99999999999999999999\nend_header\n", "non-negative count"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "line 4: unknown type 'float128'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float\nend_header\n", "property needs a type and a name"},
      {"ply\nformat ascii 1.0\nelement f 1\nproperty list float int i\nend_header\n", "'float' is not an integer type"},
      {"ply\nformat ascii 1.0\nelement f 1\nproperty list uchar int\nend_header\n", "property list needs"},
      {"ply\nformat ascii 1.0\nelement f 1\nproperty list uchar foo i\nend_header\n", "unknown type 'foo'"},
      {"ply\nformat ascii 1.0\nvertices 3\nend_header\n", "unknown keyword 'vertices'"},
      {"ply\nformat ascii 1.0\n" + v + "end_header now\n", "end_header takes no argument"},
      {"ply\nformat ascii 1.0\nelement face 0\nend_header\n", "no 'vertex' element (a cloud needs x, y, z)"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n",
       "no 'z' property in element 'vertex' (a cloud needs x, y, z)"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
       "property 'x' appears twice"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nend_header\n",
       "'x' of element 'vertex' is a list"},
  };
  for (const auto& [text, needle] : cases) expectIoError("bad.ply", text, needle);
}

TEST(PlyReader, TruncatedOrBadData) {
  const std::string le = binaryPly(false);
  expectIoError("cut.ply", le.substr(0, le.size() - 1),
                "truncated: element 'vertex' has 3 records, the data ends in record 2");
  expectIoError("cut2.ply", binaryPly(false, 10), "truncated: header says 10 vertices, data holds");
  expectIoError("huge.ply", binaryPly(false, 1000000000000000000),
                "truncated: header says 1000000000000000000 vertices");
  const std::size_t data = le.find("end_header\r\n") + 12;
  expectIoError("cutf.ply", le.substr(0, data + 5),
                "truncated: element 'face' has 2 records, the data ends in record 0");
  std::string neg = le;
  neg[data + 26 + 2] = '\xff';  // the list length (char) of vertex 0
  expectIoError("neg.ply", neg, "malformed PLY data: record 0 of element 'vertex' has a negative list length");
  std::string longlist =
      "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uint int i\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  put<std::uint32_t>(longlist, 0xffffffffu);
  expectIoError("long.ply", longlist + std::string(100, '\0'),
                "element 'face' has 1 records, the data ends in record 0");
  std::string manyfaces =
      "ply\nformat binary_little_endian 1.0\nelement face 1000000000000000000\n"
      "property list uchar int i\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n" +
      std::string(64, '\0');
  expectIoError("faces.ply", manyfaces, "truncated: element 'face'");
  // ascii
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";  // data on line 8
  expectIoError("few.ply", head + "1 2 3\n4 5\n", "truncated: header says 2 vertices, data holds 1");
  expectIoError("word.ply", head + "1 2 3\n\n4 5 six\n", "line 10: 'six' is not a number");
  const std::string faces =
      "ply\nformat ascii 1.0\nelement face 1000000000000000000\nproperty list uchar int i\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  expectIoError("af.ply", faces + "3 1 2 3\n2 1 2\n",
                "truncated: element 'face' has 1000000000000000000 records, the data ends in record 2");
  expectIoError("al.ply", faces + "-3 1 2 3\n", "line 10: list length '-3' is not a non-negative integer");
  expectIoError("al2.ply", faces + "99999999999999 1 2\n", "the data ends in record 0");
}

// ---- robustness: mutated and truncated files only ever give IoError ----

void expectNoCrash(const std::string& name, const std::string& content) {
  try {
    load(name, content);
  } catch (const IoError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": wrong exception type: " << e.what();
  }
}

TEST(Readers, TruncatedAndMutatedFilesOnlyGiveIoError) {
  std::string z_soa;
  for (int i = 0; i < 24; ++i) z_soa += static_cast<char>(i % 3);
  const std::vector<std::pair<std::string, std::string>> samples = {
      {"m.pcd", kXyzHeader + "1 2 3\n4 5 6\n"},
      {"m.pcd", pcdHeader(kMixedFields, kMixedSizes, kMixedTypes, kMixedCounts, 2, "binary") + mixedRecord(1, 2, 3) +
                    mixedRecord(4, 5, 6)},
      {"m.pcd", pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", 2, "binary_compressed") +
                    compressedBlock(std::string("\x02\x00\x01\x02\xE0\x0C\x02", 7), 24)},
      {"m.ply", kPlyAscii},
      {"m.ply", binaryPly(false)},
      {"m.ply", binaryPly(true)},
  };
  std::mt19937 rng(20260101);
  for (const auto& [name, content] : samples) {
    ASSERT_NO_THROW(load(name, content)) << content;
    for (std::size_t n = 0; n < content.size(); ++n) expectNoCrash(name, content.substr(0, n));
    for (int trial = 0; trial < 1500; ++trial) {
      std::string m = content;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits && !m.empty(); ++e) {
        const std::size_t at = rng() % m.size();
        switch (rng() % 4) {
          case 0: m[at] = static_cast<char>(rng()); break;
          case 1: m.erase(at, 1 + rng() % 8); break;
          case 2: m.insert(at, 1, "0123456789 \n-+.e\xff"[rng() % 17]); break;
          default: m[at] = static_cast<char>(m[at] ^ (1 << (rng() % 8))); break;
        }
      }
      expectNoCrash(name, m);
    }
  }
}

TEST(Readers, OneMillionPointBinaryPcdIsFast) {
  std::vector<Eigen::Vector3d> pts(1000000);
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = Eigen::Vector3d(0.25 * i, -0.5 * i, 1.0);
  const std::string path = writeFile("million.pcd", "");
  saveCloud(path, pts);
  // The first read in a process also pays for first-touching 36 MB (file buffer and points): on some VMs
  // that alone takes 0.1 s. The best of three measures the reader itself (about 3 ms).
  double first = 0, best = 1e9;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto back = loadCloud(path);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(back.size(), pts.size());
    EXPECT_EQ(back[999999], pts[999999].cast<float>().cast<double>());
    if (k == 0) first = s;
    best = std::min(best, s);
  }
  std::cout << "1 M-point binary PCD read in " << best << " s (first read " << first << " s)\n";
  EXPECT_LT(best, 0.1);
}

}  // namespace
}  // namespace surfel_nav
