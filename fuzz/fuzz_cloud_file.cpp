// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Arbitrary bytes as a PCD (fuzz_pcd) or PLY (fuzz_ply) file, through parseCloud(), the in-memory parsers
// that loadCloud() runs on a file's contents. Checks: only surfel_nav::IoError, with a one-line message naming
// the file; never more points than the bytes can hold (no allocation the file cannot justify).
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_common.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/io/cloud_io.hpp"

#if defined(SURFEL_NAV_FUZZ_PLY)
static const std::string kName = "fuzz.ply";
#else
static const std::string kName = "fuzz.pcd";
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surfel_nav;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const std::vector<Eigen::Vector3d> pts = parseCloud(bytes, kName);
    // LZF (PCD binary_compressed) expands at most 88 times; a point takes at least 12 bytes there, 3 bytes
    // in the smallest binary PLY record and 6 in ascii.
    if (pts.size() > 8 * size + 1) fuzz::fail("more points than the bytes can hold: " + std::to_string(pts.size()));
  } catch (const IoError& e) {
    const std::string msg = e.what();
    if (msg.find(kName) == std::string::npos) fuzz::fail("an IoError that does not name the file: " + msg);
    if (msg.find('\n') != std::string::npos) fuzz::fail("a multi-line message: " + msg);
  } catch (const std::exception& e) {
    fuzz::fail(std::string("an exception that is not an IoError: ") + e.what());
  }
  return 0;
}
