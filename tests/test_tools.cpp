// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The command-line tools as a user runs them: --help and --version, scene -> map -> plan
// with every output file, exit statuses, determinism for a seed, --print-config round trips, the density
// warning, and one line on stderr with exit status 1 for every class of bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tool_run.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kScene = SURFEL_NAV_SCENE_TOOL;
const std::string kMap = SURFEL_NAV_MAP_TOOL;
const std::string kPlan = SURFEL_NAV_PLAN_TOOL;

using surfel_nav::test::describe;
using surfel_nav::test::readFile;
using surfel_nav::test::ToolRun;

/// Runs a tool (no shell interpretation of the arguments), capturing stdout, stderr and the exit status.
ToolRun run(const std::string& tool, const std::vector<std::string>& args) {
  static int counter = 0;
  const fs::path base =
      fs::path(SURFEL_NAV_TOOLS_WORK_DIR) / ("run_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const ToolRun r = surfel_nav::test::runTool(tool, args, base);
  fs::remove(base.string() + ".out");
  fs::remove(base.string() + ".err");
  return r;
}

/// A fresh directory for the running test.
fs::path workDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::path(SURFEL_NAV_TOOLS_WORK_DIR) / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Json readJson(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  return Json::parse(in);
}

/// Writes scene `name` into dir and returns its path.
std::string sceneCloud(const fs::path& dir, const std::string& name, const std::vector<std::string>& extra = {}) {
  const std::string cloud = (dir / (name + ".pcd")).string();
  std::vector<std::string> args = {"--scene", name, "--out", cloud};
  args.insert(args.end(), extra.begin(), extra.end());
  const ToolRun r = run(kScene, args);
  EXPECT_EQ(r.code, 0) << describe(r);
  return cloud;
}

/// Builds the map of `cloud` into dir/<name>_map and returns the map file.
std::string buildMap(const fs::path& dir, const std::string& cloud, const std::string& name) {
  const std::string out = (dir / (name + "_map")).string();
  const ToolRun r = run(kMap, {"--cloud", cloud, "--out", out, "--image-size", "300"});
  EXPECT_EQ(r.code, 0) << describe(r);
  return (fs::path(out) / "map.surfels").string();
}

bool isPng(const fs::path& p) {
  const std::string s = readFile(p);
  return s.size() > 24 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && s.compare(12, 4, "IHDR") == 0;
}

std::vector<std::array<double, 4>> readPathCsv(const fs::path& p, std::string* header) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  *header = line;
  std::vector<std::array<double, 4>> rows;
  while (std::getline(in, line)) {
    std::array<double, 4> v{};
    char c1, c2, c3;
    std::istringstream s(line);
    s >> v[0] >> c1 >> v[1] >> c2 >> v[2] >> c3 >> v[3];
    EXPECT_TRUE(s && c1 == ',' && c2 == ',' && c3 == ',') << "malformed row: " << line;
    rows.push_back(v);
  }
  return rows;
}

TEST(Tools, HelpAndVersionExitZero) {
  for (const std::string& tool : {kScene, kMap, kPlan}) {
    const ToolRun help = run(tool, {"--help"});
    EXPECT_EQ(help.code, 0) << tool << describe(help);
    EXPECT_NE(help.out.find("Exit status"), std::string::npos) << tool;
    EXPECT_NE(help.out.find("--out"), std::string::npos) << tool;
    EXPECT_TRUE(help.err.empty()) << help.err;
    const ToolRun version = run(tool, {"--version"});
    EXPECT_EQ(version.code, 0) << tool << describe(version);
    EXPECT_NE(version.out.find("surfel_nav 0."), std::string::npos) << version.out;
  }
  const ToolRun plan_help = run(kPlan, {"--help"});
  for (const char* word : {"RRTConnect", "5 s", "--seed", "--model", "--planner", "--objective", "--time", "--map"})
    EXPECT_NE(plan_help.out.find(word), std::string::npos) << word;
}

TEST(Tools, SceneListsTheScenesAndTheirQueries) {
  const ToolRun list = run(kScene, {"--list"});
  ASSERT_EQ(list.code, 0) << describe(list);
  for (const char* name : {"flat\n", "bridge\n", "ramp_steep\n", "pier\n"})
    EXPECT_NE(list.out.find(name), std::string::npos) << name;
  const ToolRun q = run(kScene, {"--scene", "bridge", "--queries"});
  ASSERT_EQ(q.code, 0) << describe(q);
  EXPECT_NE(q.out.find("under_bridge_to_deck 0,0,0,0 8,0,5,0 solvable"), std::string::npos) << q.out;
}

TEST(Tools, SceneIsDeterministicForASeed) {
  const fs::path dir = workDir();
  for (const char* name : {"a.pcd", "b.pcd", "c.ply"}) {
    const ToolRun r = run(kScene, {"--scene", "rocks", "--seed", "7", "--out", (dir / name).string()});
    ASSERT_EQ(r.code, 0) << describe(r);
  }
  EXPECT_EQ(readFile(dir / "a.pcd"), readFile(dir / "b.pcd"));
  EXPECT_EQ(readFile(dir / "c.ply").compare(0, 4, "ply\n"), 0);
}

// The pier: a deck on a ramp over a beach, two layers over the same x, y; small enough to be quick.
TEST(Tools, SceneMapPlanWritesEveryOutput) {
  const fs::path dir = workDir();
  const std::string cloud = sceneCloud(dir, "pier");
  const fs::path map_dir = dir / "map";
  const ToolRun m = run(kMap, {"--cloud", cloud, "--out", map_dir.string(), "--image-size", "300"});
  ASSERT_EQ(m.code, 0) << describe(m);
  EXPECT_TRUE(m.err.empty()) << m.err;  // no warning for a cloud the defaults suit
  for (const char* f : {"map.surfels", "costmap.pcd", "costmap.ply", "map.png", "map.json"})
    EXPECT_TRUE(fs::is_regular_file(map_dir / f) && fs::file_size(map_dir / f) > 0) << f;
  EXPECT_TRUE(isPng(map_dir / "map.png"));
  EXPECT_EQ(readFile(map_dir / "costmap.ply").compare(0, 4, "ply\n"), 0);
  const Json mj = readJson(map_dir / "map.json");
  for (const char* k : {"points_in", "surfels", "traversable", "layers", "build_time_s", "parameters"})
    EXPECT_TRUE(mj.contains(k)) << k;
  EXPECT_GT(mj["points_in"].get<long>(), 50000);
  EXPECT_GT(mj["traversable"].get<long>(), mj["surfels"].get<long>() / 2);
  EXPECT_GE(mj["layers"].get<int>(), 2);            // the deck over the beach
  EXPECT_EQ(mj["z_quantum_m"].get<double>(), 0.0);  // a scanned scene's heights are continuous
  EXPECT_DOUBLE_EQ(mj["parameters"]["map"]["sampling_voxel_m"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(mj["parameters"]["robot"]["critics"]["tilt_deg"]["max"].get<double>(), 20.0);

  const fs::path plan_dir = dir / "plan";
  const ToolRun p = run(kPlan, {"--map", (map_dir / "map.surfels").string(), "--start", "-15,0,0", "--goal", "28,0,1.5",
                                "--out", plan_dir.string(), "--image-size", "300"});
  ASSERT_EQ(p.code, 0) << describe(p);
  EXPECT_NE(p.out.find("exact solution"), std::string::npos) << p.out;
  for (const char* f : {"path.csv", "path.ply", "plan.png", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(plan_dir / f)) << f;
  EXPECT_TRUE(isPng(plan_dir / "plan.png"));
  std::string header;
  const auto rows = readPathCsv(plan_dir / "path.csv", &header);
  EXPECT_EQ(header, "x,y,z,yaw");
  ASSERT_GE(rows.size(), 10u);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double d = std::sqrt(std::pow(rows[k][0] - rows[k - 1][0], 2) + std::pow(rows[k][1] - rows[k - 1][1], 2) +
                               std::pow(rows[k][2] - rows[k - 1][2], 2));
    ASSERT_LE(d, 0.25) << "rows " << k - 1 << " and " << k;
  }
  EXPECT_GT(rows.back()[2], 1.5);  // ends on the deck (z of the reference point, d_e above it)
  const Json s = readJson(plan_dir / "summary.json");
  for (const char* k : {"solved", "exact", "goal_gap_m", "length_m", "cost", "time_s", "planner", "model", "objective",
                        "seed", "start_snapped", "goal_snapped"})
    ASSERT_TRUE(s.contains(k)) << k;
  EXPECT_TRUE(s["solved"].get<bool>());
  EXPECT_TRUE(s["exact"].get<bool>());
  EXPECT_LT(s["goal_gap_m"].get<double>(), 0.2);
  EXPECT_GT(s["length_m"].get<double>(), 43.0);
  EXPECT_GT(s["cost"].get<double>(), 0.0);
  EXPECT_EQ(s["planner"], "RRTConnect");
  EXPECT_EQ(s["model"], "se2");
  EXPECT_EQ(s["objective"], "length");
  EXPECT_EQ(s["seed"].get<int>(), 1);
  for (const char* end : {"start_snapped", "goal_snapped"})
    for (const char* k : {"x", "y", "z", "yaw"}) EXPECT_TRUE(s[end].contains(k)) << end << "." << k;
  EXPECT_NEAR(s["start_snapped"]["x"].get<double>(), rows.front()[0], 1e-3);
  EXPECT_NEAR(s["goal_snapped"]["z"].get<double>(), rows.back()[2], 1e-3);
  EXPECT_EQ(s["states"].get<std::size_t>(), rows.size());
  EXPECT_TRUE(s["phases_s"]["read"].is_null());  // from a saved map: loaded, neither read nor built
  EXPECT_TRUE(s["phases_s"]["build"].is_null());
  EXPECT_GT(s["phases_s"]["load"].get<double>(), 0.0);
  const std::string ply = readFile(plan_dir / "path.ply");
  EXPECT_NE(ply.find("element vertex " + std::to_string(rows.size())), std::string::npos);
}

TEST(Tools, PlanBuildsTheMapFromACloudWithEveryModel) {
  const fs::path dir = workDir();
  const std::string cloud = sceneCloud(dir, "pier");
  // Negative coordinates after --start, as a user types them.
  for (const std::string model : {"se2", "dubins", "reeds_shepp"}) {
    const fs::path out = dir / model;
    const ToolRun p = run(kPlan, {"--cloud", cloud, "--start", "-8,-8,0", "--goal", "-4,-8,0,0", "--model", model,
                                  "--out", out.string(), "--image-size", "200"});
    ASSERT_EQ(p.code, 0) << model << describe(p);
    const Json s = readJson(out / "summary.json");
    EXPECT_EQ(s["model"], model);
    // Every phase of the run timed, from the cloud: read and build, no load; the phases add up to at most the
    // whole run, and planning is the planner's own time.
    const Json& ph = s["phases_s"];
    EXPECT_TRUE(ph["load"].is_null());
    double sum = 0.0;
    for (const char* k : {"read", "build", "planner_setup", "query_setup", "planning", "after_planning", "outputs"}) {
      ASSERT_TRUE(ph[k].is_number()) << k;
      EXPECT_GE(ph[k].get<double>(), 0.0) << k;
      sum += ph[k].get<double>();
    }
    EXPECT_GT(ph["build"].get<double>(), 0.0);
    EXPECT_LE(sum, ph["total"].get<double>() + 1e-3);
    EXPECT_NEAR(ph["planning"].get<double>(), s["time_s"].get<double>(), 1e-3);
  }
}

TEST(Tools, SameSeedGivesTheSamePath) {
  const fs::path dir = workDir();
  const std::string map = buildMap(dir, sceneCloud(dir, "pier"), "pier");
  std::string paths[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir / ("run" + std::to_string(k));
    const ToolRun p = run(kPlan, {"--map", map, "--start", "-15,0,0", "--goal", "28,0,1.5", "--seed", "42", "--out",
                                  out.string(), "--image-size", "200"});
    ASSERT_EQ(p.code, 0) << describe(p);
    paths[k] = readFile(out / "path.csv");
    EXPECT_EQ(readJson(out / "summary.json")["seed"].get<int>(), 42);
  }
  EXPECT_GT(paths[0].size(), 100u);
  EXPECT_EQ(paths[0], paths[1]) << "RRTConnect with the same seed gave different paths";
}

TEST(Tools, UnsolvableQueryIsReportedAsNotExact) {
  const fs::path dir = workDir();
  const std::string map = buildMap(dir, sceneCloud(dir, "ramp_steep"), "steep");
  const fs::path out = dir / "plan";
  // ground_to_plateau: the only way up is a 30 deg ramp, over the robot's 20 deg.
  const ToolRun p = run(kPlan, {"--map", map, "--start", "-20,0,0", "--goal", "25,0,8.66025", "--time", "1", "--out",
                                out.string(), "--image-size", "200"});
  ASSERT_TRUE(p.code == 1 || p.code == 2) << describe(p);
  const Json s = readJson(out / "summary.json");
  EXPECT_FALSE(s["exact"].get<bool>());
  EXPECT_EQ(s["solved"].get<bool>(), p.code == 2);
  if (p.code == 2) {
    EXPECT_GT(s["goal_gap_m"].get<double>(), 1.0);
    EXPECT_TRUE(fs::is_regular_file(out / "path.csv"));
  } else {
    EXPECT_EQ(p.err.rfind("error: ", 0), 0u) << p.err;
  }
  EXPECT_TRUE(isPng(out / "plan.png"));
}

TEST(Tools, UnreachableGoalExitsOneAtOnceNamingTheNearestReachableSurface) {
  const fs::path dir = workDir();
  const std::string map = buildMap(dir, sceneCloud(dir, "pockets"), "pockets");
  const fs::path out = dir / "unreachable";
  // hall_to_closed_yard: yard B has no opening. A 60 s budget that must not be used.
  const ToolRun p = run(kPlan, {"--map", map, "--start", "0,-2,0", "--goal", "-10,6,0", "--time", "60", "--out",
                                out.string(), "--image-size", "200"});
  ASSERT_EQ(p.code, 1) << describe(p);
  EXPECT_EQ(p.err.rfind("error: unreachable", 0), 0u) << p.err;
  const Json s = readJson(out / "summary.json");
  EXPECT_EQ(s["status"], "unreachable");
  EXPECT_TRUE(s["unreachable"].get<bool>());
  EXPECT_EQ(s["time_s"].get<double>(), 0.0) << "nothing planned";
  const double d = s["nearest_reachable"]["distance_m"].get<double>();
  EXPECT_GT(d, 2.0);  // outside yard B's walls and their bands of non-traversable surfels
  EXPECT_LT(d, 5.0);
  EXPECT_FALSE(fs::exists(out / "path.csv"));
}

TEST(Tools, PrintConfigRoundTripsThroughConfig) {
  const fs::path dir = workDir();
  const ToolRun a = run(kMap, {"--print-config"});
  const ToolRun b = run(kPlan, {"--print-config"});
  ASSERT_EQ(a.code, 0) << describe(a);
  ASSERT_EQ(b.code, 0) << describe(b);
  EXPECT_EQ(a.out, b.out);
  for (const char* key : {"sampling_voxel_m:", "neighbor_radius_m:", "tilt_deg:", "clearance_m:", "w_tilt:",
                          "motion_model:", "turning_radius_m:", "elevation_m:", "max_step_m:", "motion_resolution_m:",
                          "planner: RRTConnect", "time_s: 5", "[deg]", "[m]"})
    EXPECT_NE(a.out.find(key), std::string::npos) << key;
  const fs::path yaml = dir / "defaults.yaml";
  std::ofstream(yaml) << a.out;
  const std::string cloud = sceneCloud(dir, "flat", {"--spacing", "0.2"});
  const ToolRun m1 = run(kMap, {"--cloud", cloud, "--out", (dir / "plain").string(), "--image-size", "200"});
  const ToolRun m2 = run(kMap, {"--cloud", cloud, "--config", yaml.string(), "--out", (dir / "configured").string(),
                                "--image-size", "200"});
  ASSERT_EQ(m1.code, 0) << describe(m1);
  ASSERT_EQ(m2.code, 0) << describe(m2);
  const Json p1 = readJson(dir / "plain" / "map.json")["parameters"];
  const Json p2 = readJson(dir / "configured" / "map.json")["parameters"];
  EXPECT_EQ(p1, p2) << p1.dump(1) << "\n" << p2.dump(1);
  EXPECT_EQ(readJson(dir / "configured" / "map.json")["surfels"], readJson(dir / "plain" / "map.json")["surfels"]);
  // A changed value reaches the map.
  std::ofstream(dir / "coarse.yaml") << "map:\n  sampling_voxel_m: 0.4\n  neighbor_radius_m: 1.2\n";
  const ToolRun m3 = run(kMap, {"--cloud", cloud, "--config", (dir / "coarse.yaml").string(), "--out",
                                (dir / "coarse").string(), "--image-size", "200"});
  ASSERT_EQ(m3.code, 0) << describe(m3);
  EXPECT_DOUBLE_EQ(readJson(dir / "coarse" / "map.json")["parameters"]["map"]["sampling_voxel_m"].get<double>(), 0.4);
  EXPECT_LT(readJson(dir / "coarse" / "map.json")["surfels"].get<long>(),
            readJson(dir / "plain" / "map.json")["surfels"].get<long>());
}

TEST(Tools, SparseCloudGetsAHintInsteadOfASilentEmptyMap) {
  const fs::path dir = workDir();
  const std::string cloud = sceneCloud(dir, "flat", {"--spacing", "1.0"});  // 1 point/m^2
  const ToolRun m = run(kMap, {"--cloud", cloud, "--out", (dir / "map").string(), "--image-size", "200"});
  ASSERT_EQ(m.code, 0) << describe(m);
  EXPECT_NE(m.err.find("warning: "), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("fewer than min_neighbors"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("neighbor_radius_m (try"), std::string::npos) << m.err;
  EXPECT_FALSE(readJson(dir / "map" / "map.json")["warnings"].empty());
}

struct BadCase {
  std::string what;
  std::string tool;
  std::vector<std::string> args;
  std::string expect;  // in the error line
};

TEST(Tools, EveryBadInputGivesOneLineAndExitOne) {
  const fs::path dir = workDir();
  const std::string pier = sceneCloud(dir, "pier");
  const std::string pier_map = buildMap(dir, pier, "pier");
  const std::string steep_map = buildMap(dir, sceneCloud(dir, "ramp_steep"), "steep");
  const auto file = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir / name, std::ios::binary) << content;
    return (dir / name).string();
  };
  const std::string pier_bytes = readFile(pier);
  const std::string truncated = file("truncated.pcd", pier_bytes.substr(0, pier_bytes.size() / 3));
  const std::string garbage = file("garbage.pcd", "this is not a point cloud\n");
  const std::string bad_ply = file(
      "bad.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nend_header\n1 2\n3 4\n");
  const std::string nan_pcd =
      file("nan.pcd",
           "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
           "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\nnan 0 0\n1 nan 2\ninf 0 0\n");
  const std::string map_bytes = readFile(pier_map);
  const std::string truncated_map = file("truncated.surfels", map_bytes.substr(0, map_bytes.size() / 2));
  const std::string bad_yaml = file("bad.yaml", "map:\n  sampling_voxel_m: [0.2\n");
  const std::string unknown_key = file("unknown.yaml", "map:\n  samplng_voxel_m: 0.3\n");
  const std::string ill_typed = file("typed.yaml", "robot:\n  width_m: wide\n");
  const std::string out_of_range = file("range.yaml", "robot:\n  critics:\n    tilt_deg:\n      max: -5\n");
  const std::string elevation = file("elevation.yaml", "robot:\n  elevation_m: 0.3\n");
  const std::string out = (dir / "out").string();
  const std::vector<std::string> plan = {"--map", pier_map, "--out", out};
  const auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const std::vector<BadCase> cases = {
      {"missing cloud", kMap, {"--cloud", (dir / "nope.pcd").string(), "--out", out}, "nope.pcd"},
      {"directory as cloud", kMap, {"--cloud", dir.string(), "--out", out}, "directory"},
      {"unknown cloud extension", kMap, {"--cloud", file("cloud.xyz", "1 2 3\n"), "--out", out}, "cloud.xyz"},
      {"malformed PCD", kMap, {"--cloud", garbage, "--out", out}, "malformed"},
      {"truncated PCD", kMap, {"--cloud", truncated, "--out", out}, "truncated"},
      {"PLY without z", kMap, {"--cloud", bad_ply, "--out", out}, "'z'"},
      {"no finite point", kMap, {"--cloud", nan_pcd, "--out", out}, "NaN"},
      {"missing --out", kMap, {"--cloud", pier}, "--out"},
      {"unknown option", kMap, {"--cloud", pier, "--out", out, "--bogus"}, "--bogus"},
      {"invalid YAML", kMap, {"--cloud", pier, "--config", bad_yaml, "--out", out}, "invalid YAML"},
      {"unknown key", kMap, {"--cloud", pier, "--config", unknown_key, "--out", out}, "map.samplng_voxel_m"},
      {"ill-typed value", kPlan, with(plan, {"--config", ill_typed, "--start", "-15,0,0", "--goal", "28,0,1.5"}),
       "robot.width_m"},
      {"out-of-range value", kPlan, with(plan, {"--config", out_of_range, "--start", "-15,0,0", "--goal", "28,0,1.5"}),
       "robot.critics.tilt_deg.max"},
      {"missing config", kMap, {"--cloud", pier, "--config", (dir / "none.yaml").string(), "--out", out}, "none.yaml"},
      {"unknown scene", kScene, {"--scene", "volcano", "--out", (dir / "v.pcd").string()}, "unknown scene 'volcano'"},
      {"bad scene seed", kScene, {"--scene", "flat", "--seed", "x", "--out", (dir / "v.pcd").string()}, "--seed"},
      {"unknown planner", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,1.5", "--planner", "Teleport"}),
       "unknown planner"},
      {"unknown model", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,1.5", "--model", "hovercraft"}),
       "motion model"},
      {"unknown objective", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,1.5", "--objective", "speed"}),
       "objective"},
      {"two coordinates", kPlan, with(plan, {"--start", "1,2", "--goal", "28,0,1.5"}), "--start"},
      {"letters for numbers", kPlan, with(plan, {"--start", "a,b,c", "--goal", "28,0,1.5"}), "--start"},
      {"bad goal yaw", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,1.5,north"}), "--goal"},
      {"negative time", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,1.5", "--time", "-1"}), "--time"},
      {"time not a number", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,1.5", "--time", "soon"}),
       "--time"},
      {"zero seed", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,1.5", "--seed", "0"}), "--seed"},
      {"missing start", kPlan, with(plan, {"--goal", "28,0,1.5"}), "--start"},
      {"cloud and map", kPlan, with(plan, {"--cloud", pier, "--start", "-15,0,0", "--goal", "28,0,1.5"}), "--map"},
      {"start off the map", kPlan, with(plan, {"--start", "500,500,0", "--goal", "28,0,1.5"}),
       "nearest traversable surface is"},
      {"goal high above the map", kPlan, with(plan, {"--start", "-15,0,0", "--goal", "28,0,40"}), "goal"},
      {"goal on the 30 deg ramp",
       kPlan,
       {"--map", steep_map, "--out", out, "--start", "-20,0,0", "--goal", "8,0,4.62"},
       "non-traversable (tilt"},
      {"missing map",
       kPlan,
       {"--map", (dir / "none.surfels").string(), "--out", out, "--start", "0,0,0", "--goal", "1,0,0"},
       "none.surfels"},
      {"truncated map",
       kPlan,
       {"--map", truncated_map, "--out", out, "--start", "0,0,0", "--goal", "1,0,0"},
       "truncated.surfels"},
      {"a cloud as map", kPlan, {"--map", pier, "--out", out, "--start", "0,0,0", "--goal", "1,0,0"}, "pier.pcd"},
      {"map and robot disagree on d_e", kPlan,
       with(plan, {"--config", elevation, "--start", "-15,0,0", "--goal", "28,0,1.5"}), "elevation_m"},
      {"output is a file", kMap, {"--cloud", pier, "--out", pier}, "not a directory"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    const ToolRun r = run(c.tool, c.args);
    EXPECT_EQ(r.code, 1) << describe(r);
    ASSERT_FALSE(r.err.empty()) << describe(r);
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << "'" << c.expect << "' not in: " << r.err;
  }
}

}  // namespace
