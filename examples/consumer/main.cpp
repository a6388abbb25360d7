// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// Builds the surfel map of a PCD/PLY cloud and prints its statistics.
//   surfel_nav_consumer CLOUD.(pcd|ply)      build and print
//   surfel_nav_consumer --make-cloud FILE    write the synthetic "bridge" scene to FILE
#include <iostream>
#include <string>

#include <surfel_nav/surfel_nav.hpp>

int main(int argc, char** argv) {
  try {
    if (argc == 3 && std::string(argv[1]) == "--make-cloud") {
      surfel_nav::saveCloud(argv[2], surfel_nav::makeScene("bridge").points);
      return 0;
    }
    if (argc != 2) {
      std::cerr << "usage: surfel_nav_consumer CLOUD.(pcd|ply) | --make-cloud FILE\n";
      return 1;
    }
    const surfel_nav::SurfelMap map = surfel_nav::SurfelMap::fromFile(argv[1]);
    const surfel_nav::MapStats& s = map.stats();
    std::cout << "points " << s.points_in << ", surfels " << s.surfels << ", traversable " << s.traversable
              << ", layers " << s.max_layers << ", built in " << s.build_seconds << " s\n";
    // Under the deck of the bridge scene two layers must be found.
    return map.stats().max_layers >= 2 && map.stats().traversable > 0 ? 0 : 1;
  } catch (const surfel_nav::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
