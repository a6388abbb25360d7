// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// From a pcl::PointCloud to a path, as the README's library example: reads a PCD with PCL, builds its surfel
// map, and plans with the default planner.
//   surfel_nav_consumer CLOUD.pcd X,Y,Z X,Y,Z   plan from the first point to the second (yaw 0)
//   surfel_nav_consumer --make-cloud FILE.pcd    write the synthetic "bridge" scene and print its query
//                                                under_bridge_to_deck (start and goal, x,y,z)
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <surfel_nav/surfel_nav.hpp>

namespace {

Eigen::Vector4d parsePoint(const std::string& s) {
  double x = 0, y = 0, z = 0;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf", &x, &y, &z) != 3) throw surfel_nav::ParameterError("not X,Y,Z: " + s);
  return {x, y, z, 0.0};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc == 3 && std::string(argv[1]) == "--make-cloud") {
      const surfel_nav::Scene scene = surfel_nav::makeScene("bridge");
      surfel_nav::saveCloud(argv[2], scene.points);
      for (const auto& q : scene.queries)
        if (q.name == "under_bridge_to_deck")
          std::cout << q.start.x() << "," << q.start.y() << "," << q.start.z() << " " << q.goal.x() << "," << q.goal.y()
                    << "," << q.goal.z() << "\n";
      return 0;
    }
    if (argc != 4) {
      std::cerr << "usage: surfel_nav_consumer CLOUD.pcd X,Y,Z X,Y,Z | --make-cloud FILE.pcd\n";
      return 1;
    }
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    if (pcl::io::loadPCDFile(argv[1], *cloud) != 0) {
      std::cerr << "error: PCL cannot read " << argv[1] << "\n";
      return 1;
    }
    surfel_nav::RobotModel robot;  // footprint, clearance, max tilt, d_e, SE2 / Dubins / Reeds-Shepp
    auto map = std::make_shared<const surfel_nav::SurfelMap>(surfel_nav::buildSurfelMap(cloud, robot.mapParams()));
    const surfel_nav::MapStats& s = map->stats();
    std::cout << "points " << s.points_in << ", surfels " << s.surfels << ", traversable " << s.traversable
              << ", layers " << s.max_layers << ", built in " << s.build_seconds << " s\n";
    surfel_nav::PlannerOptions options;  // planner by name, objective, time budget
    options.time_s = 10.0;
    surfel_nav::SurfelPlanner planner(map, robot, options);
    const surfel_nav::PlanResult r = planner.plan(parsePoint(argv[2]), parsePoint(argv[3]));
    std::cout << (r.exact ? "exact" : "not exact") << " path of " << r.length_m << " m, " << r.states.size()
              << " states, by " << r.planner << " in " << r.time_s << " s\n";
    return r.exact && s.max_layers >= 2 ? 0 : 1;
  } catch (const surfel_nav::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
