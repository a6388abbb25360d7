// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The committed seed corpora of the fuzzers (fuzz/corpus/) are valid inputs: every PCD and PLY seed parses,
// every saved-map seed loads. Seeds that the readers refuse would leave the fuzzers starting from nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "surfel_nav/io/map_io.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/map/surfel_map.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> seeds(const std::string& target) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(SURFEL_NAV_FUZZ_CORPUS) / target)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(FuzzCorpus, CloudSeedsParse) {
  for (const char* target : {"fuzz_pcd", "fuzz_ply"}) {
    const auto files = seeds(target);
    EXPECT_GE(files.size(), 4u) << target;
    for (const auto& f : files) {
      std::vector<Eigen::Vector3d> pts;
      EXPECT_NO_THROW(pts = surfel_nav::loadCloud(f.string())) << f;
      EXPECT_GE(pts.size(), 3u) << f;
    }
  }
}

TEST(FuzzCorpus, MapSeedsLoad) {
  const auto files = seeds("fuzz_map_load");
  EXPECT_GE(files.size(), 2u);
  for (const auto& f : files) {
    surfel_nav::SurfelMap map;
    EXPECT_NO_THROW(map = surfel_nav::loadMap(f.string())) << f;
    EXPECT_GT(map.size(), 0u) << f;
  }
}

}  // namespace
