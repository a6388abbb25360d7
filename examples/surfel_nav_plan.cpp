// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// surfel_nav_plan: plans a ground-robot path on a cloud's surfel map with OMPL and writes the path, a picture
// and a summary.
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <surfel_nav/io/map_io.hpp>
#include <surfel_nav/errors.hpp>
#include <surfel_nav/ompl/planning.hpp>
#include <surfel_nav/version.hpp>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "config.hpp"
#include "mapping.hpp"
#include "output.hpp"
#include "render.hpp"

namespace st = surfel_nav::tools;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kTool = "surfel_nav_plan";

/// OMPL's messages go to stderr (stdout keeps the tool's own one-line summary).
class StderrOutput : public ompl::msg::OutputHandler {
public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    const char* tag = level >= ompl::msg::LOG_ERROR ? "error" : level == ompl::msg::LOG_WARN ? "warning" : "info";
    std::cerr << "ompl " << tag << ": " << text << "\n";
  }
};

Json poseJson(const Eigen::Vector4d& p) {
  return {{"x", st::rounded(p[0], 4)},
          {"y", st::rounded(p[1], 4)},
          {"z", st::rounded(p[2], 4)},
          {"yaw", st::rounded(p[3], 4)}};
}

/// Each state as "x<sep>y<sep>z<sep>yaw\n", six decimals (as printf's %.6f: std::to_chars rounds the same
/// exact binary value, at a fifth of the cost), for both path files.
std::vector<std::string> pathLines(const std::vector<Eigen::Vector4d>& states, char sep) {
  std::vector<std::string> lines;
  lines.reserve(states.size());
  char buf[4 * 330];  // a double in fixed notation has at most 309 digits before the point
  for (const auto& s : states) {
    char* at = buf;
    for (int k = 0; k < 4; ++k) {
      at = std::to_chars(at, buf + sizeof buf - 1, s[k], std::chars_format::fixed, 6).ptr;
      *at++ = k < 3 ? sep : '\n';
    }
    lines.emplace_back(buf, at);
  }
  return lines;
}

void writePathCsv(const std::string& path, const std::vector<std::string>& lines) {
  std::string text = "x,y,z,yaw\n";
  for (const std::string& l : lines) text += l;
  st::writeTextFile(path, text);
}

void writePathPly(const std::string& path, const std::vector<std::string>& lines) {
  std::string text = "ply\nformat ascii 1.0\ncomment surfel_nav path: x y z [m] (the robot's reference point), yaw [rad]\n"
                     "element vertex " +
                     std::to_string(lines.size()) +
                     "\nproperty double x\nproperty double y\nproperty double z\nproperty float yaw\nelement edge " +
                     std::to_string(lines.empty() ? 0 : lines.size() - 1) +
                     "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const std::string& l : lines) text += l;
  for (std::size_t k = 1; k < lines.size(); ++k) text += std::to_string(k - 1) + " " + std::to_string(k) + "\n";
  st::writeTextFile(path, text);
}

std::string formatPose(const Eigen::Vector4d& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p[0], p[1], p[2]);
  return buf;
}

int run(int argc, char** argv) {
  const auto run_t0 = std::chrono::steady_clock::now();
  CLI::App app;
  app.name(kTool);
  // The defaults the help states come from the configuration table (a default-constructed ToolConfig).
  const auto dflt = [](const char* key) { return st::configDefault(key); };
  st::configureApp(
      app,
      "Plans a ground-robot path on the surfel map of a point cloud with OMPL (elevation state space).\n\n"
      "  surfel_nav_plan (--cloud FILE | --map FILE.surfels) --start x,y,z[,yaw] --goal x,y,z[,yaw] --out DIR\n"
      "                  [--config FILE.yaml] [--model se2|dubins|reeds_shepp] [--planner NAME]\n"
      "                  [--objective length|cost|combined] [--time SECONDS] [--seed N]\n\n"
      "The map is built from --cloud with the config, or loaded from surfel_nav_map's map.surfels. Writes into\n"
      "DIR: path.csv (header x,y,z,yaw; one state per row, at most robot.motion_resolution_m = " +
          dflt("robot.motion_resolution_m") +
          " m apart),\n"
          "path.ply (the path as a polyline), plan.png (the map with the path, start S, goal G and the elevation\n"
          "along the path) and summary.json. Poses: metres in the cloud's frame, yaw in radians (0 = +x); where\n"
          "surfaces overlap (a deck above a road) z picks the surface. Start and goal move onto the nearest\n"
          "traversable surface within planner.snap_tolerance_m = " +
          dflt("planner.snap_tolerance_m") +
          " m.\n"
          "Defaults: planner " +
          dflt("planner.planner") + " with a " + dflt("planner.time_s") +
          " s budget (it returns at its first solution, well under a second\n"
          "on a 100 m map, then the path is shortcut and smoothed), objective " +
          dflt("planner.objective") + ", model " + dflt("robot.motion_model") + ", seed 1.",
      "  0  an exact solution: the path reaches the goal (within planner.goal_tolerance_m)\n"
      "  2  an approximate solution: the path ends short of the goal (goal_gap_m in summary.json)\n"
      "  1  no solution; an unreachable goal (not in the start's connected region: answered at once,\n"
      "     with the reachable surface nearest to it); or bad input: missing or malformed file, start or goal off the "
      "map or on\n"
      "     non-traversable ground, unknown planner or model, malformed number, invalid config\n");
  std::string cloud, map_file, config, out, start_text, goal_text, model, planner_name, objective, time_text,
      seed_text = "1";
  bool print_config = false, verbose = false;
  int image_px = 900;
  auto* cloud_opt = app.add_option("--cloud", cloud, "Input cloud, .pcd or .ply (the map is built with the config)")
                        ->type_name("FILE");
  auto* map_opt = app.add_option("--map", map_file, "A map written by surfel_nav_map (map.surfels) instead of --cloud")
                      ->type_name("FILE");
  cloud_opt->excludes(map_opt);
  app.add_option("--start", start_text, "Start pose [m, rad]")->type_name("x,y,z[,yaw]");
  app.add_option("--goal", goal_text, "Goal pose [m, rad]")->type_name("x,y,z[,yaw]");
  app.add_option("--config", config, "YAML configuration (see --print-config); defaults otherwise")->type_name("FILE");
  app.add_option(
         "--model", model,
         "Motion model: se2, dubins or reeds_shepp (default: robot.motion_model, " + dflt("robot.motion_model") + ")")
      ->type_name("MODEL");
  app.add_option("--planner", planner_name,
                 "OMPL planner (default: planner.planner, " + dflt("planner.planner") +
                     "); e.g. PRMstar, RRTstar, BITstar, "
                     "InformedRRTstar, LazyPRMstar, KPIECE1 (the full list in --print-config)")
      ->type_name("NAME");
  app.add_option("--objective", objective,
                 "length, cost or combined (default: planner.objective, " + dflt("planner.objective") + ")")
      ->type_name("OBJECTIVE");
  app.add_option("--time", time_text,
                 "Planning time budget [s] (default: planner.time_s, " + dflt("planner.time_s") + ")")
      ->type_name("SECONDS");
  app.add_option("--seed", seed_text,
                 "Seed of OMPL's random numbers, an integer >= 1; the same seed gives the same "
                 "path with the single-threaded planners")
      ->type_name("N")
      ->capture_default_str();
  app.add_option("--out", out, "Output directory (created if missing)")->type_name("DIR");
  app.add_option("--image-size", image_px, "Longer side of a plan.png panel [pixels], 100 to 8000")
      ->type_name("PX")
      ->check(CLI::Range(100, 8000).description(""))
      ->capture_default_str();
  app.add_flag("--print-config", print_config, "Print the default configuration (documented YAML) and exit");
  app.add_flag("--verbose", verbose, "Show OMPL's informational messages (on stderr)");
  st::parseArgs(app, argc, argv, {"--start", "--goal", "--time", "--seed"});

  if (print_config) {
    std::cout << st::defaultConfigYaml();
    return st::kExitOk;
  }
  if (cloud.empty() && map_file.empty()) throw st::UsageError("one of --cloud or --map is required");
  if (start_text.empty()) throw st::UsageError("--start is required (x,y,z[,yaw])");
  if (goal_text.empty()) throw st::UsageError("--goal is required (x,y,z[,yaw])");
  if (out.empty()) throw st::UsageError("--out is required (the output directory)");
  const Eigen::Vector4d start = st::parsePose(start_text, "--start");
  const Eigen::Vector4d goal = st::parsePose(goal_text, "--goal");
  const std::uint32_t seed = st::parseSeed(seed_text, "--seed");
  st::ToolConfig cfg = config.empty() ? st::ToolConfig{} : st::loadConfig(config);
  if (!model.empty()) cfg.robot.motion_model = surfel_nav::parseMotionModel(model);
  if (!planner_name.empty()) cfg.planner.planner = st::canonicalPlanner(planner_name);
  if (!objective.empty()) cfg.planner.objective = surfel_nav::parseObjective(objective);
  if (!time_text.empty()) {
    cfg.planner.time_s = st::parsePositiveSeconds(time_text, "--time");
  }
  cfg.robot.validate();

  static StderrOutput handler;  // outlives every OMPL object
  ompl::msg::useOutputHandler(&handler);
  ompl::msg::setLogLevel(verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(seed);  // before any OMPL object draws its own seed
  st::ensureDirectory(out);

  // The map: built from the cloud with the config, or loaded (its own build parameters).
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  std::shared_ptr<const surfel_nav::SurfelMap> map;
  double map_s = 0.0, read_s = 0.0;
  if (!cloud.empty()) {
    const st::BuiltMap built = st::buildMapFromCloud(cloud, cfg.mapParams());
    map = built.map;
    map_s = built.total_s;
    read_s = built.read_s;
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    map = std::make_shared<const surfel_nav::SurfelMap>(surfel_nav::loadMap(map_file));
    map_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double de = map->params().elevation_m;
    if (std::abs(de - cfg.robot.elevation_m) > 1e-9) {
      std::ostringstream m;
      m << "the map " << map_file << " was built with elevation_m = " << de << " m but robot.elevation_m is "
        << cfg.robot.elevation_m << " m: rebuild the map with this config, or set robot.elevation_m: " << de;
      throw st::UsageError(m.str());
    }
  }

  const auto planner_t0 = Clock::now();
  surfel_nav::SurfelPlanner planner(map, cfg.robot, cfg.planner);
  const double planner_s = since(planner_t0);
  const surfel_nav::Traversability& trav = planner.traversability();
  std::vector<std::string> warnings = st::checkMap(*map, &trav);
  if (!map_file.empty() && !config.empty() &&
      st::mapParamsJson(map->params())["map"] != st::configJson(cfg, true)["map"])
    warnings.push_back("the map section of " + config + " is not used with --map: " + map_file +
                       " keeps the parameters it was built with (rebuild it with surfel_nav_map --config)");
  const bool optimizing = surfel_nav::allocatePlanner(planner.simpleSetup()->getSpaceInformation(), cfg.planner.planner)
                              ->getSpecs()
                              .optimizingPaths;
  if (!optimizing && cfg.planner.objective != surfel_nav::ObjectiveKind::Length)
    warnings.push_back(cfg.planner.planner + " does not optimise: the " + surfel_nav::toString(cfg.planner.objective) +
                       " objective only guides the path simplification; use an optimizing planner (PRMstar, RRTstar, "
                       "BITstar, InformedRRTstar) to minimise it");
  st::printWarnings(kTool, warnings);

  const auto plan_t0 = Clock::now();
  const surfel_nav::PlanResult r = planner.plan(start, goal);  // PlanningError for a start or goal off the surface
  const double plan_s = since(plan_t0);
  const auto write_t0 = Clock::now();
  const int code = r.exact ? st::kExitOk : r.solved ? st::kExitApproximate : st::kExitFailure;

  // Outputs.
  const std::string csv = st::joinPath(out, "path.csv"), ply = st::joinPath(out, "path.ply");
  if (r.solved) {
    writePathCsv(csv, pathLines(r.states, ','));
    writePathPly(ply, pathLines(r.states, ' '));
  } else {
    st::removeIfExists(csv);  // no stale path from an earlier run
    st::removeIfExists(ply);
  }
  st::PathOverlay overlay;
  overlay.states = r.states;
  overlay.start = r.start.pose.head<3>();
  overlay.goal = r.goal.pose.head<3>();
  for (const auto& s : r.states) {
    const surfel_nav::SurfacePoint occ = trav.occupant(s.head<3>());
    overlay.costs.push_back(occ ? trav.cost(occ.surfel) : trav.maxCost());
    overlay.traversable.push_back(occ && trav.traversable(occ.surfel));
  }
  st::MapLook look;
  look.max_cost = trav.maxCost();
  look.max_panel_px = image_px;
  look.cost = [&](std::uint32_t i) { return static_cast<double>(trav.cost(i)); };  // judged by this robot's critics
  look.traversable = [&](std::uint32_t i) { return trav.traversable(i); };
  look.failed = [&](std::uint32_t i) { return trav.failed(i); };
  char title[256];
  if (r.solved)
    std::snprintf(title, sizeof title, "%s path: %.1f m, cost %.0f, %s %s, %.2f s", r.exact ? "exact" : "approximate",
                  r.length_m, r.cost, r.planner.c_str(), surfel_nav::toString(cfg.robot.motion_model).c_str(),
                  r.time_s);
  else if (r.unreachable)
    std::snprintf(title, sizeof title, "unreachable: the goal is not in the start's connected region");
  else
    std::snprintf(title, sizeof title, "no path found: %s %s, %.1f s", r.planner.c_str(),
                  surfel_nav::toString(cfg.robot.motion_model).c_str(), cfg.planner.time_s);
  look.title = title;
  st::renderMap(*map, look, &overlay).savePng(st::joinPath(out, "plan.png"));
  const double write_s = since(write_t0);

  Json j;
  j["tool"] = kTool;
  j["version"] = SURFEL_NAV_VERSION_STRING;
  j["status"] = r.exact ? "exact" : r.solved ? "approximate" : r.unreachable ? "unreachable" : "none";
  j["unreachable"] = r.unreachable;
  if (r.unreachable && std::isfinite(r.nearest_reachable_m))
    j["nearest_reachable"] = {{"position",
                               {st::rounded(r.nearest_reachable.x(), 4), st::rounded(r.nearest_reachable.y(), 4),
                                st::rounded(r.nearest_reachable.z(), 4)}},
                              {"distance_m", st::rounded(r.nearest_reachable_m, 4)}};
  j["setup_s"] = st::rounded(r.setup_s, 4);
  j["exit_code"] = code;
  j["solved"] = r.solved;
  j["exact"] = r.exact;
  j["goal_gap_m"] = r.solved ? Json(st::rounded(r.goal_gap_m, 4)) : Json(nullptr);
  j["length_m"] = st::rounded(r.length_m, 4);
  j["cost"] = st::rounded(r.cost, 3);
  j["objective_cost"] = r.solved ? Json(st::rounded(r.objective_cost, 4)) : Json(nullptr);
  j["time_s"] = st::rounded(r.time_s, 3);
  j["time_budget_s"] = cfg.planner.time_s;
  j["planner"] = r.planner;
  j["model"] = surfel_nav::toString(cfg.robot.motion_model);
  j["objective"] = surfel_nav::toString(cfg.planner.objective);
  j["seed"] = seed;
  j["start_requested"] = poseJson(start);
  j["goal_requested"] = poseJson(goal);
  j["start_snapped"] = poseJson(r.start.pose);
  j["start_snapped"]["moved_m"] = st::rounded(r.start.moved_m, 4);
  j["goal_snapped"] = poseJson(r.goal.pose);
  j["goal_snapped"]["moved_m"] = st::rounded(r.goal.moved_m, 4);
  j["states"] = r.states.size();
  j["message"] = r.message;
  // Wall time of each phase of this run: the map (read and build, or load), the planner's set-up (the robot's
  // traversability and regions), the query's set-up, planning, what follows it (path simplification,
  // densification) and the path files and picture (this summary aside).
  const double post_s = std::max(0.0, plan_s - r.setup_s - r.time_s);
  j["phases_s"] = {{"read", cloud.empty() ? Json(nullptr) : Json(st::rounded(read_s, 4))},
                   {"build", cloud.empty() ? Json(nullptr) : Json(st::rounded(map_s - read_s, 4))},
                   {"load", cloud.empty() ? Json(st::rounded(map_s, 4)) : Json(nullptr)},
                   {"planner_setup", st::rounded(planner_s, 4)},
                   {"query_setup", st::rounded(r.setup_s, 4)},
                   {"planning", st::rounded(r.time_s, 4)},
                   {"after_planning", st::rounded(post_s, 4)},
                   {"outputs", st::rounded(write_s, 4)},
                   {"total", st::rounded(since(run_t0), 4)}};
  j["map"] = {{"source", cloud.empty() ? map_file : cloud},
              {"from", cloud.empty() ? "map" : "cloud"},
              {"surfels", map->size()},
              {"traversable", trav.traversableIndices().size()},
              {"layers", map->stats().max_layers},
              {"time_s", st::rounded(map_s, 3)}};
  j["files"] = r.solved ? Json::array({"path.csv", "path.ply", "plan.png", "summary.json"})
                        : Json::array({"plan.png", "summary.json"});
  j["warnings"] = warnings;
  j["parameters"] = st::configJson(cfg, false);
  if (!map_file.empty())
    j["parameters"]["map"] = st::mapParamsJson(map->params())["map"];  // a loaded map keeps its own build parameters
  st::writeJson(st::joinPath(out, "summary.json"), j);

  if (r.solved)
    std::printf("%s: %s solution, %.2f m, cost %.1f, goal gap %.3f m, %zu states, %s/%s/%s, %.2f s -> %s\n", kTool,
                r.exact ? "exact" : "approximate", r.length_m, r.cost, r.goal_gap_m, r.states.size(), r.planner.c_str(),
                surfel_nav::toString(cfg.robot.motion_model).c_str(),
                surfel_nav::toString(cfg.planner.objective).c_str(), r.time_s, out.c_str());
  else if (r.unreachable)
    std::printf("%s: unreachable, answered in %.3f s without planning -> %s\n", kTool, r.setup_s, out.c_str());
  else
    std::printf("%s: no solution from %s to %s within %.1f s (%s) -> %s\n", kTool, formatPose(r.start.pose).c_str(),
                formatPose(r.goal.pose).c_str(), cfg.planner.time_s, r.planner.c_str(), out.c_str());
  if (!r.solved) std::cerr << "error: " << st::oneLine(r.message.empty() ? "no solution" : r.message) << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  return st::guardedMain(kTool, [&] { return run(argc, argv); });
}
