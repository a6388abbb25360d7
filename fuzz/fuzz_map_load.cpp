// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Arbitrary bytes as a saved map (SurfelMap::load from a file). The format ends in a checksum (XXH64; FNV-1a
// 64 in a file of version 2); to get past it, an input whose first byte is odd has its last 8 bytes replaced
// by the checksum of the rest its version field asks for, so the fuzzer reaches the parser behind it (a
// hostile file with a valid checksum). Checks: only
// surfel_nav::IoError; a map that loads answers queries, and saving and loading it again reproduces the
// same file bytes.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "io/checksum.hpp"
#include "surfel_nav/io/map_io.hpp"
#include "surfel_nav/map/surfel_map.hpp"

namespace {

void exercise(const surfel_nav::SurfelMap& map) {
  using surfel_nav::fuzz::fail;
  const std::size_t n = map.size();
  for (std::size_t k = 0; k < n && k < 64; ++k) {
    const std::size_t i = (k * 7919) % n;
    const Eigen::Vector3d e = map.elevatedPosition(i);
    (void)map.surfaceNear(e, 0.5);
    (void)map.layersAt(e.x(), e.y());
    (void)map.snap(e, 1.0, [&](std::uint32_t j) { return map.surfel(j).traversable(); });
    (void)map.occupant(e);
    (void)map.nearestSurfels(e, 4, 1.0);
    const auto o = map.occupant(e);
    if (o && std::isnan(map.surfel(o.surfel).cost)) fail("NaN cost at an elevated surfel");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = e;
    (void)map.anyPointInBox(pose, {0.5, 0.3, 0.4});
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surfel_nav;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (size > 8 && (data[0] & 1u)) {
    std::uint32_t version = 0;
    if (size >= 12) std::memcpy(&version, bytes.data() + 8, 4);
    const std::uint64_t h = detail::mapFileChecksum(version, bytes.data(), size - 8);
    std::memcpy(bytes.data() + size - 8, &h, 8);
  }
  static const std::string path = fuzz::scratchPath(".surfels");
  static const std::string again = fuzz::scratchPath(".again.surfels");
  fuzz::writeBytes(path, bytes.data(), bytes.size());
  SurfelMap map;
  if (!fuzz::expectOnlyErrors("SurfelMap::load", [&] { map = loadMap(path); })) return 0;
  // A map that loaded is as good as a built one: queries, save, reload and save again must all work.
  try {
    exercise(map);
    saveMap(map, again);
    const std::string first = fuzz::readBytes(again);
    const SurfelMap back = loadMap(again);
    if (back.size() != map.size() || back.pointCount() != map.pointCount()) fuzz::fail("load(save(map)) differs");
    saveMap(back, again);
    if (fuzz::readBytes(again) != first) fuzz::fail("save(load(file)) is not stable");
  } catch (const std::exception& e) {
    fuzz::fail(std::string("a map that loaded fails to query, save or reload: ") + e.what());
  }
  return 0;
}
