// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The map core alone: builds the surfel map of a 10 % ramp, checks its tilt against the analytic one, judges
// it for a robot, and saves and reloads it. Exit status 0 when every check holds.
#if __has_include(<ompl/base/StateSpace.h>)
#error "OMPL is on the include path of a project that links surfel_nav::core only"
#endif
#if __has_include(<pcl/point_cloud.h>)
#error "PCL is on the include path of a project that links surfel_nav::core only"
#endif

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include <surfel_nav/errors.hpp>
#include <surfel_nav/io/map_io.hpp>
#include <surfel_nav/map/surfel_map.hpp>
#include <surfel_nav/map/traversability.hpp>

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : "ramp.surfels";
  try {
    // A 20 m x 8 m ramp rising 10 % along x, points every 0.1 m.
    constexpr double kGrade = 0.10;
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 80; ++j) points.emplace_back(0.1 * i, 0.1 * j, kGrade * 0.1 * i);
    auto map = std::make_shared<const surfel_nav::SurfelMap>(surfel_nav::SurfelMap::build(points));
    const double expected_deg = std::atan(kGrade) * 180.0 / M_PI;
    std::size_t off = 0;
    for (const surfel_nav::Surfel& s : map->surfels())
      if (std::abs(s.tilt_deg - expected_deg) > 0.5) ++off;
    const surfel_nav::Traversability robot_view(map, surfel_nav::RobotModel{});
    surfel_nav::saveMap(*map, path);
    const surfel_nav::SurfelMap back = surfel_nav::loadMap(path);
    std::cout << map->size() << " surfels, " << off << " off the analytic tilt " << expected_deg << " deg, "
              << robot_view.traversableIndices().size() << " traversable, reloaded " << back.size() << "\n";
    return off == 0 && robot_view.traversableIndices().size() == map->size() && back.size() == map->size() ? 0 : 1;
  } catch (const surfel_nav::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
