// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// surfel_nav_scene: writes one of the built-in synthetic scenes as a PCD or PLY cloud.
#include <surfel_nav/io/cloud_io.hpp>
#include <surfel_nav/scenes/scenes.hpp>

#include <cstdio>
#include <iostream>

#include "cli.hpp"

namespace st = surfel_nav::tools;

namespace {

std::string pose(const Eigen::Vector4d& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%g,%g,%g,%g", p[0], p[1], p[2], p[3]);
  return buf;
}

int run(int argc, char** argv) {
  CLI::App app;
  app.name("surfel_nav_scene");
  st::configureApp(app,
                   "Writes a built-in synthetic scene as a point cloud.\n\n"
                   "  surfel_nav_scene --scene NAME --out FILE.pcd [--seed N]\n"
                   "  surfel_nav_scene --list\n"
                   "  surfel_nav_scene --scene NAME --queries\n\n"
                   "z up, metres, 0.1 m point spacing by default; PCD or PLY by the extension of --out. The same\n"
                   "scene, seed and spacing give the same file.",
                   "  0  the cloud was written (or the list printed)\n"
                   "  1  bad input: unknown scene, malformed number, unwritable file\n");
  std::string scene, out, seed_text = "1", spacing_text = "0.1";
  bool list = false, queries = false;
  app.add_option("--scene", scene, "Scene name (see --list)")->type_name("NAME");
  app.add_option("--out", out, "Output cloud, .pcd (binary, x y z float) or .ply (binary, x y z double)")
      ->type_name("FILE");
  app.add_option("--seed", seed_text, "Seed of the scene's noise and clutter, an integer >= 1")
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--spacing", spacing_text, "Point spacing on the surfaces [m]; the scenes are designed for 0.1")
      ->type_name("M")
      ->capture_default_str();
  app.add_flag("--list", list, "Print the scene names, one a line, and exit");
  app.add_flag("--queries", queries,
               "Print the scene's start/goal queries (name start goal solvable why; poses x,y,z,yaw) and exit");
  st::parseArgs(app, argc, argv, {"--seed", "--spacing"});

  if (list) {
    for (const std::string& n : surfel_nav::sceneNames()) std::cout << n << "\n";
    return st::kExitOk;
  }
  if (scene.empty()) throw st::UsageError("--scene is required (see --list for the names)");
  const std::uint32_t seed = st::parseSeed(seed_text, "--seed");
  const double spacing = st::parseDouble(spacing_text, "--spacing");
  if (!(spacing >= 0.01))
    throw st::UsageError("--spacing: expected a point spacing >= 0.01 m, got '" + spacing_text + "'");
  if (!queries && out.empty()) throw st::UsageError("--out is required (a .pcd or .ply file)");
  const surfel_nav::Scene s = surfel_nav::makeScene(scene, seed, spacing);
  if (queries) {
    for (const auto& q : s.queries)
      std::cout << q.name << " " << pose(q.start) << " " << pose(q.goal) << " " << (q.solvable ? "solvable" : "unsolvable")
                << " " << q.why << "\n";
    return st::kExitOk;
  }
  surfel_nav::saveCloud(out, s.points);
  std::cout << "wrote " << out << ": scene " << s.name << ", " << s.points.size() << " points (seed " << seed
            << ") - " << s.description << "\n";
  return st::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return st::guardedMain("surfel_nav_scene", [&] { return run(argc, argv); });
}
