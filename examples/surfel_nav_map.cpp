// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// surfel_nav_map: builds the surfel traversability map of a PCD or PLY cloud and writes the map, the
// cost-coloured cloud, a picture and statistics.
#include <surfel_nav/io/map_io.hpp>
#include <surfel_nav/map/surfel_map.hpp>
#include <surfel_nav/version.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>

#include "cli.hpp"
#include "config.hpp"
#include "mapping.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "render.hpp"

namespace st = surfel_nav::tools;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kTool = "surfel_nav_map";

Json vec(const Eigen::Vector3d& v, int decimals = 4) {
  return Json::array({st::rounded(v.x(), decimals), st::rounded(v.y(), decimals), st::rounded(v.z(), decimals)});
}

int run(int argc, char** argv) {
  CLI::App app;
  app.name(kTool);
  st::configureApp(app,
                   "Builds the surfel traversability map of a point cloud.\n\n"
                   "  surfel_nav_map --cloud FILE [--config FILE.yaml] --out DIR\n"
                   "  surfel_nav_map --print-config > robot.yaml\n\n"
                   "The cloud is a PCD (any PCL encoding) or PLY file with x, y, z in metres, z up. Writes into DIR:\n"
                   "map.surfels (the map, for surfel_nav_plan --map), costmap.pcd and costmap.ply (the surfels\n"
                   "coloured by cost: green 0, yellow, orange M; red non-traversable), map.png (top-down costs with\n"
                   "a colour bar and a scale; a second panel shows the upper surfaces where surfaces overlap) and\n"
                   "map.json (points, surfels, traversable surfels, layers, build time, the parameters used).\n"
                   "Warns on stderr when the parameters do not suit the cloud (e.g. too sparse for neighbor_radius_m).",
                   "  0  the map was written (warnings on stderr when the parameters do not suit the cloud)\n"
                   "  1  bad input: missing, unreadable or malformed cloud or config, no finite point, bad option\n");
  std::string cloud, config, out;
  bool print_config = false;
  int image_px = 900;
  app.add_option("--cloud", cloud, "Input cloud, .pcd (any PCL encoding) or .ply")->type_name("FILE");
  app.add_option("--config", config, "YAML configuration (see --print-config); defaults otherwise")->type_name("FILE");
  app.add_option("--out", out, "Output directory (created if missing)")->type_name("DIR");
  app.add_option("--image-size", image_px, "Longer side of a map.png panel [pixels], 100 to 8000")
      ->type_name("PX")
      ->check(CLI::Range(100, 8000).description(""))
      ->capture_default_str();
  app.add_flag("--print-config", print_config, "Print the default configuration (documented YAML) and exit");
  bool print_markdown = false;
  app.add_flag("--print-config-markdown", print_markdown,
               "Print the configuration keys as README.md's Markdown tables (between their marker lines) and exit");
  st::parseArgs(app, argc, argv, {});

  if (print_config) {
    std::cout << st::defaultConfigYaml();
    return st::kExitOk;
  }
  if (print_markdown) {
    std::cout << st::configMarkdownTables();
    return st::kExitOk;
  }
  if (cloud.empty()) throw st::UsageError("--cloud is required (a .pcd or .ply file)");
  if (out.empty()) throw st::UsageError("--out is required (the output directory)");
  const st::ToolConfig cfg = config.empty() ? st::ToolConfig{} : st::loadConfig(config);
  st::ensureDirectory(out);

  const st::BuiltMap built = st::buildMapFromCloud(cloud, cfg.mapParams());
  const surfel_nav::SurfelMap& map = *built.map;
  const std::vector<std::string> warnings = st::checkMap(map);
  st::printWarnings(kTool, warnings);

  const auto t0 = std::chrono::steady_clock::now();
  st::PhaseDisplay progress(st::stderrIsTerminal() && map.stats().points_in > st::kProgressPoints);
  progress.phase("writing");
  // The three map files (disk-bound) are written on a second thread while the picture is drawn (CPU-bound);
  // each file is written atomically, and a failure of either side is reported after both have ended.
  std::future<void> files = std::async(std::launch::async, [&map, &out] {
    saveMap(map, st::joinPath(out, "map.surfels"));
    exportCostCloud(map, st::joinPath(out, "costmap.pcd"));
    exportCostCloud(map, st::joinPath(out, "costmap.ply"));
  });
  const surfel_nav::MapStats& s = map.stats();
  const double max_cost = map.params().critics.max_cost;
  st::MapLook look;
  look.max_cost = max_cost;
  look.max_panel_px = image_px;
  look.cost = [&](std::uint32_t i) { return static_cast<double>(map.surfel(i).cost); };
  look.traversable = [&](std::uint32_t i) { return map.surfel(i).traversable(); };
  look.failed = [&](std::uint32_t i) { return map.surfel(i).failed; };
  char title[256];
  std::snprintf(title, sizeof title, "%s: %zu surfels, %zu traversable, %zu layers",
                std::filesystem::path(cloud).filename().string().c_str(), s.surfels, s.traversable, s.max_layers);
  look.title = title;
  try {
    st::renderMap(map, look).savePng(st::joinPath(out, "map.png"));
  } catch (...) {
    files.wait();
    throw;
  }
  files.get();  // rethrows the files' error, if any
  const double files_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const Eigen::AlignedBox3d box = map.bounds();
  Json j;
  j["tool"] = kTool;
  j["version"] = SURFEL_NAV_VERSION_STRING;
  j["cloud"] = cloud;
  j["config"] = config.empty() ? Json(nullptr) : Json(config);
  j["points_in"] = s.points_in;
  j["points_used"] = s.points_used;
  j["surfels"] = s.surfels;
  j["traversable"] = s.traversable;
  j["too_few_points"] = s.too_few_points;
  j["layers"] = s.max_layers;
  j["build_time_s"] = st::rounded(s.build_seconds, 3);
  j["read_time_s"] = st::rounded(built.read_s, 3);
  j["write_time_s"] = st::rounded(files_s, 3);  // map.surfels, the cost clouds and map.png (this file aside)
  j["density_points_per_m2"] = st::rounded(st::pointDensity(map), 1);
  j["z_quantum_m"] = st::rounded(s.z_quantum_m, 4);
  j["origin"] = vec(map.origin());
  j["bounds"] = {{"min", vec(box.min())}, {"max", vec(box.max())}};
  j["files"] = Json::array({"map.surfels", "costmap.pcd", "costmap.ply", "map.png", "map.json"});
  j["warnings"] = warnings;
  j["parameters"] = st::mapParamsJson(map.params());
  st::writeJson(st::joinPath(out, "map.json"), j);
  progress.finish();
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::printf(
      "%s: %zu points -> %zu surfels (%zu traversable, %zu layers); read %.2f s, built %.2f s, wrote %.2f s -> %s\n",
      kTool, s.points_in, s.surfels, s.traversable, s.max_layers, built.read_s, s.build_seconds, write_s, out.c_str());
  return st::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return st::guardedMain(kTool, [&] { return run(argc, argv); });
}
