// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// surfel_nav_scene: writes one of the built-in synthetic scenes as a PCD or PLY cloud.
#include <surfel_nav/io/cloud_io.hpp>
#include <surfel_nav/map/preprocess.hpp>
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
                   "  surfel_nav_scene --scene NAME --out FILE.pcd [--seed N] [--voxel LEAF] [--quantize-z Q]\n"
                   "  surfel_nav_scene --list\n"
                   "  surfel_nav_scene --scene NAME --queries\n\n"
                   "z up, metres, 0.1 m point spacing by default; PCD or PLY by the extension of --out. The same\n"
                   "scene, seed and spacing give the same file. --voxel and --quantize-z degrade the cloud as a real\n"
                   "one may be: voxel down-sampling first (one point per occupied voxel, its centroid), then every z\n"
                   "rounded to a multiple of Q.",
                   "  0  the cloud was written (or the list printed)\n"
                   "  1  bad input: unknown scene, malformed or out-of-range number, unwritable file\n");
  std::string scene, out, seed_text = "1", spacing_text = "0.1", voxel_text, quantize_text;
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
  CLI::Option* voxel_opt =
      app.add_option("--voxel", voxel_text,
                     "Write the scene voxel-downsampled: one point per occupied voxel of side LEAF [m] (> 0), the "
                     "centroid of its points, like PCL's VoxelGrid")
          ->type_name("LEAF");
  CLI::Option* quantize_opt =
      app.add_option("--quantize-z", quantize_text,
                     "Round every z to the nearest multiple of Q [m] (> 0), as a cloud stored on a height grid; after "
                     "--voxel")
          ->type_name("Q");
  app.add_flag("--list", list, "Print the scene names, one a line, and exit");
  app.add_flag("--queries", queries,
               "Print the scene's start/goal queries (name start goal solvable why; poses x,y,z,yaw) and exit");
  st::parseArgs(app, argc, argv, {"--seed", "--spacing", "--voxel", "--quantize-z"});

  if (list) {
    for (const std::string& n : surfel_nav::sceneNames()) std::cout << n << "\n";
    return st::kExitOk;
  }
  if (scene.empty()) throw st::UsageError("--scene is required (see --list for the names)");
  const std::uint32_t seed = st::parseSeed(seed_text, "--seed");
  const double spacing = st::parseDouble(spacing_text, "--spacing");
  if (!(spacing >= 0.01))
    throw st::UsageError("--spacing: expected a point spacing >= 0.01 m, got '" + spacing_text + "'");
  const auto positive = [](const CLI::Option* given, const std::string& text, const std::string& what,
                           const std::string& expected) {
    if (given->count() == 0) return 0.0;
    const double v = st::parseDouble(text, what);
    if (!(v > 0.0)) throw st::UsageError(what + ": expected " + expected + " > 0 m, got '" + text + "'");
    return v;
  };
  const double voxel = positive(voxel_opt, voxel_text, "--voxel", "a voxel leaf");
  const double quantum = positive(quantize_opt, quantize_text, "--quantize-z", "a z step");
  if (!queries && out.empty()) throw st::UsageError("--out is required (a .pcd or .ply file)");
  surfel_nav::Scene s = surfel_nav::makeScene(scene, seed, spacing);
  if (queries) {
    for (const auto& q : s.queries)
      std::cout << q.name << " " << pose(q.start) << " " << pose(q.goal) << " "
                << (q.solvable ? "solvable" : "unsolvable") << " " << q.why << "\n";
    return st::kExitOk;
  }
  std::string degraded;
  if (voxel > 0.0) {
    s.points = surfel_nav::voxelDownsample(s.points, voxel);
    degraded += ", voxel " + voxel_text + " m";
  }
  if (quantum > 0.0) {
    s.points = surfel_nav::quantizeZ(std::move(s.points), quantum);
    degraded += ", z quantised to " + quantize_text + " m";
  }
  surfel_nav::saveCloud(out, s.points);
  std::cout << "wrote " << out << ": scene " << s.name << ", " << s.points.size() << " points (seed " << seed
            << degraded << ") - " << s.description << "\n";
  return st::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return st::guardedMain("surfel_nav_scene", [&] { return run(argc, argv); });
}
