// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "bench_common.hpp"
#include "terrain.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/ompl/surfel_validity.hpp"
#include "surfel_nav/version.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace surfel_nav {
namespace bench {

namespace {
/// The repository's root: $SURFEL_NAV_REPO (scripts/bench-env exports it), else the working directory.
std::filesystem::path repoRoot() {
  const char* env = std::getenv("SURFEL_NAV_REPO");
  std::error_code ec;
  return env && *env ? std::filesystem::path(env) : std::filesystem::current_path(ec);
}

/// Whether a problems file's map source (a scene, a terrain, or a cloud path relative to the repository, as
/// writeJson saves it) names the map loaded from `source` (a path as given, relative to the working directory).
bool sameSource(const std::string& saved, const std::string& source) {
  if (saved == source) return true;
  if (saved.find(':') != std::string::npos || source.find(':') != std::string::npos) return false;  // scene:, terrain:
  std::error_code ec;
  const std::filesystem::path a =
      std::filesystem::path(saved).is_absolute() ? std::filesystem::path(saved) : repoRoot() / saved;
  const std::filesystem::path b = std::filesystem::absolute(source, ec);
  const std::filesystem::path ca = std::filesystem::weakly_canonical(a, ec),
                              cb = std::filesystem::weakly_canonical(b, ec);
  return !ca.empty() && ca == cb;
}
constexpr double kPi = 3.14159265358979323846;
constexpr double kDefaultRadius = 0.6;   // r_s of the published configuration
constexpr double kDefaultVoxel = 0.2;    // d_s of the published configuration
constexpr double kPointsPerDisc = 20.0;  // wanted points within r_s

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string stem(const std::string& path) {
  std::string base = path.substr(path.find_last_of('/') + 1);
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

bool fileExists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

nlohmann::json vec(const Eigen::Vector4d& v) { return {v[0], v[1], v[2], v[3]}; }
Eigen::Vector4d vec4(const nlohmann::json& j) {
  return Eigen::Vector4d(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>(), j.at(3).get<double>());
}
}  // namespace

// ------------------------------------------------------------------------------------------------------------

void addMapOptions(CLI::App& app, MapOptions& opt, bool required) {
  auto* cloud = app.add_option("--cloud", opt.cloud, "Point cloud file (PCD or PLY, z up, metres)");
  auto* scene = app.add_option("--scene", opt.scene,
                               "Built-in synthetic scene (flat, ramp_gentle, ramp_steep, hills, "
                               "pit, bridge, pier, tunnel, rough_patch, rocks)");
  auto* terrain = app.add_option("--terrain", opt.terrain_m,
                                 "Synthetic terrain (the hills of bench_map_build) over SIDE x SIDE m [m]")
                      ->check(CLI::PositiveNumber);
  app.add_option("--terrain-spacing", opt.terrain_spacing_m, "Point spacing of --terrain [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cloud->excludes(scene);
  scene->excludes(cloud);
  terrain->excludes(cloud)->excludes(scene);
  if (required) {
    // CLI11 2.1 has no "one of" group helper that reads well in --help; check in loadMap instead.
  }
  app.add_option("--voxel", opt.voxel_m, "Surfel sampling voxel d_s [m] (default: automatic from the density)")
      ->check(CLI::PositiveNumber);
  app.add_option("--radius", opt.radius_m, "Surfel neighbourhood radius r_s [m] (default: automatic)")
      ->check(CLI::PositiveNumber);
  app.add_option("--robot-height", opt.robot_height_m,
                 "Robot body height [m]; turns the body check on (default: 0.5 m with the body check on the tunnel "
                 "and pier scenes, else 1.0 m without)")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", opt.threads, "Map build threads (0 = all cores)")->capture_default_str();
}

AutoParams autoParams(const std::vector<Eigen::Vector3d>& points) {
  AutoParams a;
  std::unordered_map<std::int64_t, std::uint32_t> cells;
  cells.reserve(points.size() / 8 + 16);
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const auto cx = static_cast<std::int64_t>(std::floor(p.x() / 2.0));
    const auto cy = static_cast<std::int64_t>(std::floor(p.y() / 2.0));
    ++cells[cx * 4194304 + cy];
  }
  const double area = 4.0 * static_cast<double>(std::max<std::size_t>(1, cells.size()));
  a.density_pts_per_m2 = static_cast<double>(points.size()) / area;
  const double r = std::sqrt(kPointsPerDisc / (kPi * std::max(a.density_pts_per_m2, 1e-9)));
  a.radius_m = std::max(kDefaultRadius, std::ceil(r * 10.0 - 1e-9) / 10.0);
  a.voxel_m = std::max(kDefaultVoxel, std::round(a.radius_m / 3.0 * 20.0) / 20.0);
  return a;
}

RobotModel robotFor(const std::string& map_name, double robot_height_m, std::string* note) {
  RobotModel robot;
  std::ostringstream n;
  if (robot_height_m > 0.0) {
    robot.height_m = robot_height_m;
    robot.check_body = true;
    n << "body " << robot_height_m << " m high, body check on (--robot-height)";
  } else if (map_name == "tunnel" || map_name == "pier") {
    robot.height_m = 0.5;
    robot.check_body = true;
    n << "body 0.5 m high, body check on (the " << map_name << " scene's queries are built for the short robot)";
  } else {
    n << "RobotModel defaults (body 1.0 m, no body check)";
  }
  // No critic is rescaled for a larger r_s: the height difference is the step across the fitted plane
  // (HeightDiff::PlaneStep), which means the same at any r_s.
  if (note) *note = n.str();
  return robot;
}

nlohmann::json LoadedMap::describe() const {
  nlohmann::json j;
  j["name"] = name;
  j["source"] = source;
  j["points"] = points.size();
  j["density_pts_per_m2"] = automatic.density_pts_per_m2;
  j["voxel_m"] = map->params().sampling_voxel_m;
  j["radius_m"] = map->params().neighbor_radius_m;
  j["voxel_source"] = voxel_overridden ? "--voxel" : "automatic";
  j["radius_source"] = radius_overridden ? "--radius" : "automatic";
  j["surfels"] = map->size();
  j["traversable"] = traversable;
  j["build_s"] = build_s;
  j["robot"] = {{"motion_model", toString(robot.motion_model)},
                {"height_m", robot.height_m},
                {"check_body", robot.check_body},
                {"max_tilt_deg", robot.maxTiltDeg()},
                {"max_step_m", robot.max_step_m},
                {"height_diff_max_m", robot.critics.height_diff_m.max},
                {"turning_radius_m", robot.turning_radius_m},
                {"note", robot_note}};
  const Eigen::AlignedBox3d b = map->bounds();
  j["bounds_min"] = {b.min().x(), b.min().y(), b.min().z()};
  j["bounds_max"] = {b.max().x(), b.max().y(), b.max().z()};
  return j;
}

LoadedMap loadMap(const MapOptions& opt) {
  if (static_cast<int>(!opt.cloud.empty()) + static_cast<int>(!opt.scene.empty()) +
          static_cast<int>(opt.terrain_m > 0.0) !=
      1)
    throw ParameterError("give exactly one of --cloud FILE, --scene NAME or --terrain SIDE");
  LoadedMap m;
  if (opt.terrain_m > 0.0) {
    std::ostringstream name, source;
    name << "terrain_" << opt.terrain_m << "m";
    source << "terrain:" << opt.terrain_m << ":" << opt.terrain_spacing_m;
    m.name = name.str();
    m.source = source.str();
    m.points = makeTerrainSquare(opt.terrain_m, opt.terrain_spacing_m, opt.scene_seed);
  } else if (!opt.scene.empty()) {
    Scene s = makeScene(opt.scene, opt.scene_seed);
    m.name = s.name;
    m.source = "scene:" + s.name;
    m.is_scene = true;
    m.points = std::move(s.points);
    m.queries = std::move(s.queries);
  } else {
    m.points = loadCloud(opt.cloud);
    m.name = stem(opt.cloud);
    m.source = opt.cloud;
  }
  m.automatic = autoParams(m.points);
  const double voxel = opt.voxel_m > 0.0 ? opt.voxel_m : m.automatic.voxel_m;
  const double radius = opt.radius_m > 0.0 ? opt.radius_m : m.automatic.radius_m;
  m.voxel_overridden = opt.voxel_m > 0.0;
  m.radius_overridden = opt.radius_m > 0.0;
  m.robot = robotFor(m.name, opt.robot_height_m, &m.robot_note);
  SurfelMapParams params = m.robot.mapParams();
  params.sampling_voxel_m = voxel;
  params.neighbor_radius_m = radius;
  params.num_threads = opt.threads;
  const auto t0 = Clock::now();
  m.map = std::make_shared<const SurfelMap>(SurfelMap::build(m.points, params));
  m.build_s = since(t0);
  Traversability trav(m.map, m.robot);
  m.traversable = trav.traversableIndices().size();
  std::fprintf(stderr,
               "map %s: %zu points (%.1f pts/m^2), d_s %.2f m (%s), r_s %.2f m (%s), %zu surfels, %zu traversable, "
               "built in %.2f s; robot: %s\n",
               m.name.c_str(), m.points.size(), m.automatic.density_pts_per_m2, voxel,
               m.voxel_overridden ? "--voxel" : "auto", radius, m.radius_overridden ? "--radius" : "auto",
               m.map->size(), m.traversable, m.build_s, m.robot_note.c_str());
  return m;
}

// ------------------------------------------------------------------------------------------------------------

nlohmann::json ProblemSet::toJson() const {
  nlohmann::json j;
  j["format"] = "surfel_nav problems v1";
  j["map_source"] = map_source;
  j["voxel_m"] = voxel_m;
  j["radius_m"] = radius_m;
  j["requested"] = {{"count", options.count},
                    {"min_distance_m", options.min_distance_m},
                    {"max_distance_m", options.max_distance_m},
                    {"verify_time_s", options.verify_time_s},
                    {"verify_planner", options.verify_planner},
                    {"seed", options.seed},
                    {"class", options.problem_class}};
  j["min_distance_m"] = min_distance_m;
  j["max_distance_m"] = max_distance_m;
  j["distance_scaled"] = distance_scaled;
  j["distance_note"] = distance_note;
  j["candidates"] = candidates;
  j["rejected_region"] = rejected_region;
  j["rejected_snap"] = rejected_snap;
  j["rejected_verify"] = rejected_verify;
  j["generation_s"] = generation_s;
  j["problems"] = nlohmann::json::array();
  for (const Problem& p : problems)
    j["problems"].push_back({{"name", p.name},
                             {"start", vec(p.start)},
                             {"goal", vec(p.goal)},
                             {"distance_m", p.distance_m},
                             {"verify_time_s", p.verify_time_s},
                             {"verify_length_m", p.verify_length_m}});
  j["unreachable"] = nlohmann::json::array();
  for (const Problem& p : unreachable)
    j["unreachable"].push_back(
        {{"name", p.name}, {"start", vec(p.start)}, {"goal", vec(p.goal)}, {"distance_m", p.distance_m}});
  return j;
}

ProblemSet ProblemSet::fromJson(const nlohmann::json& j) {
  if (j.value("format", "") != "surfel_nav problems v1") throw IoError("not a surfel_nav problems file");
  ProblemSet s;
  s.map_source = j.at("map_source");
  s.voxel_m = j.at("voxel_m");
  s.radius_m = j.at("radius_m");
  const auto& r = j.at("requested");
  s.options.count = r.at("count");
  s.options.min_distance_m = r.at("min_distance_m");
  s.options.max_distance_m = r.at("max_distance_m");
  s.options.verify_time_s = r.at("verify_time_s");
  s.options.verify_planner = r.at("verify_planner");
  s.options.seed = r.at("seed");
  s.options.problem_class = r.value("class", "random");
  s.min_distance_m = j.at("min_distance_m");
  s.max_distance_m = j.at("max_distance_m");
  s.distance_scaled = j.at("distance_scaled");
  s.distance_note = j.value("distance_note", "");
  s.candidates = j.value("candidates", 0);
  s.rejected_region = j.value("rejected_region", 0);
  s.rejected_snap = j.value("rejected_snap", 0);
  s.rejected_verify = j.value("rejected_verify", 0);
  s.generation_s = j.value("generation_s", 0.0);
  for (const auto& p : j.at("problems")) {
    Problem q;
    q.name = p.at("name");
    q.start = vec4(p.at("start"));
    q.goal = vec4(p.at("goal"));
    q.distance_m = p.at("distance_m");
    q.verify_time_s = p.value("verify_time_s", 0.0);
    q.verify_length_m = p.value("verify_length_m", 0.0);
    s.problems.push_back(q);
  }
  for (const auto& p : j.value("unreachable", nlohmann::json::array())) {
    Problem q;
    q.name = p.at("name");
    q.start = vec4(p.at("start"));
    q.goal = vec4(p.at("goal"));
    q.distance_m = p.at("distance_m");
    s.unreachable.push_back(q);
  }
  return s;
}

void addProblemOptions(CLI::App& app, ProblemOptions& opt, std::string& problems_file) {
  app.add_option("--problems", opt.count, "Number of random problems")->capture_default_str();
  app.add_option("--min-distance", opt.min_distance_m, "Minimum start-goal Euclidean distance [m]")
      ->capture_default_str();
  app.add_option("--max-distance", opt.max_distance_m, "Maximum start-goal Euclidean distance [m]")
      ->capture_default_str();
  app.add_option("--verify-time", opt.verify_time_s,
                 "Time of the verification run (PRM* with surfel sampling, stops at the first exact solution) [s]")
      ->capture_default_str();
  app.add_option("--class", opt.problem_class, "Problem class: random, long, scan, multilevel, pocket")
      ->check(CLI::IsMember({"random", "long", "scan", "multilevel", "pocket"}))
      ->capture_default_str();
  app.add_option("--verify-planner", opt.verify_planner, "Planner of the verification run")->capture_default_str();
  app.add_option("--max-attempts", opt.max_attempts, "Verify at most this many candidates (0 = 20 x --problems)")
      ->capture_default_str();
  app.add_option("--problems-file", problems_file,
                 "Load the problems from this file if it exists, else generate them and save them there "
                 "(default: OUT/problems_<map>.json, always regenerated)");
}

ProblemSet generateProblems(const LoadedMap& m, const ProblemOptions& opt) {
  const auto t0 = Clock::now();
  ProblemSet set;
  set.map_source = m.source;
  set.voxel_m = m.map->params().sampling_voxel_m;
  set.radius_m = m.map->params().neighbor_radius_m;
  set.options = opt;
  if (!(opt.min_distance_m >= 0.0) || !(opt.max_distance_m > opt.min_distance_m))
    throw ParameterError("need 0 <= --min-distance < --max-distance");

  Traversability trav(m.map, m.robot);
  const std::vector<std::int32_t>& regions = trav.regions();
  // The largest connected region bounds the distances a problem can have.
  std::unordered_map<std::int32_t, std::size_t> region_size;
  for (std::uint32_t i : trav.traversableIndices()) ++region_size[regions[i]];
  std::int32_t largest = -1;
  std::size_t largest_size = 0;
  for (const auto& [r, n] : region_size)
    if (n > largest_size || (n == largest_size && r < largest)) largest = r, largest_size = n;
  if (largest < 0)
    throw PlanningError("the map has no traversable surface for this robot: no problem can be generated");
  Eigen::AlignedBox3d box;
  for (std::uint32_t i : trav.traversableIndices())
    if (regions[i] == largest) box.extend(m.map->elevatedPosition(i));
  const double diagonal = (box.max() - box.min()).norm();
  set.min_distance_m = opt.min_distance_m;
  set.max_distance_m = opt.max_distance_m;
  if (opt.max_distance_m > 0.6 * diagonal) {
    const double f = 0.6 * diagonal / opt.max_distance_m;
    set.min_distance_m *= f;
    set.max_distance_m *= f;
    set.distance_scaled = true;
    std::ostringstream n;
    n.precision(3);
    n << "largest connected traversable region is " << diagonal << " m across (" << largest_size
      << " surfels): distances scaled by " << f << " from [" << opt.min_distance_m << ", " << opt.max_distance_m
      << "] to [" << set.min_distance_m << ", " << set.max_distance_m << "] m";
    set.distance_note = n.str();
    std::fprintf(stderr, "problems: %s\n", set.distance_note.c_str());
  }

  PlannerOptions popt;
  popt.planner = opt.verify_planner;
  popt.time_s = opt.verify_time_s;
  popt.surfel_sampling = true;
  popt.simplify = false;
  SurfelPlanner verifier(m.map, m.robot, popt);
  // Stop at the first exact solution: any solution proves the problem solvable.
  verifier.simpleSetup()->getOptimizationObjective()->setCostThreshold(
      ob::Cost(std::numeric_limits<double>::infinity()));

  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  const std::vector<std::uint32_t>& cand = trav.traversableIndices();
  std::uniform_int_distribution<std::size_t> pick(0, cand.size() - 1);
  const bool multilevel = opt.problem_class == "multilevel", pocket = opt.problem_class == "pocket";
  const double ds = m.map->params().sampling_voxel_m;
  // Openness of a goal: the fraction of kPocketRays horizontal rays from it that run kPocketRadius over
  // traversable ground of its region (a point every d_s within d_s of such a surfel). Surfel counts would not
  // do: surfels are denser along walls than in the open.
  const auto onGround = [&](const Eigen::Vector3d& q, std::int32_t region) {
    return static_cast<bool>(
        m.map->snap(q, ds, [&](std::uint32_t j) { return trav.traversable(j) && regions[j] == region; }));
  };
  const auto openRays = [&](std::uint32_t g) {
    const Eigen::Vector3d c = m.map->elevatedPosition(g);
    int open = 0;
    for (int k = 0; k < kPocketRays; ++k) {
      const double a = 2.0 * kPi * k / kPocketRays;
      bool clear = true;
      for (double t = ds; t <= kPocketRadius + 1e-9 && clear; t += ds)
        clear = onGround(c + t * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), regions[g]);
      open += clear;
    }
    return static_cast<double>(open) / kPocketRays;
  };
  // A pocket goal stands on solid ground (every ray clear for kSolidRadius: not on a sliver at the edge of a
  // wall's band, which regions() may join but no motion reaches) with few rays clear to kPocketRadius: a dead
  // end, a strip, a yard's corner.
  const auto pocketGoal = [&](std::uint32_t a, std::uint32_t c) {
    if (regions[c] != regions[a]) return false;
    const Eigen::Vector3d p = m.map->elevatedPosition(c);
    for (int k = 0; k < kPocketRays; ++k) {
      const double t = 2.0 * kPi * k / kPocketRays;
      if (!onGround(p + kSolidRadius * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0), regions[c])) return false;
    }
    return openRays(c) <= kPocketOpenness;
  };
  const auto goalFits = [&](std::uint32_t a, std::uint32_t c) {
    if (multilevel && std::abs(m.map->elevatedPosition(c).z() - m.map->elevatedPosition(a).z()) < kMultilevelDz)
      return false;
    return !pocket || pocketGoal(a, c);
  };
  const std::size_t max_attempts = opt.max_attempts > 0 ? opt.max_attempts : 20 * std::max<std::size_t>(1, opt.count);
  std::size_t verified = 0, goalless_starts = 0;
  while (set.problems.size() < opt.count && verified < max_attempts) {
    // Start anywhere; goal at a distance in range (rejection sampling over the traversable surfels).
    const std::uint32_t a = cand[pick(rng)];
    // The hard classes start on the largest region: not on a wall's top or a fragment of a scan.
    if (opt.problem_class != "random" && regions[a] != largest) continue;
    const Eigen::Vector3d pa = m.map->elevatedPosition(a);
    std::uint32_t b = SurfacePoint::kNone;
    for (int k = 0; k < 2000 && b == SurfacePoint::kNone; ++k) {
      const std::uint32_t c = cand[pick(rng)];
      const double d = (m.map->elevatedPosition(c) - pa).norm();
      if (d >= set.min_distance_m && d <= set.max_distance_m && goalFits(a, c)) b = c;
    }
    if (b == SurfacePoint::kNone) {
      if (++goalless_starts > 50 * max_attempts) {  // the class has (almost) no goal at this range
        std::fprintf(stderr, "problems: no goal of class %s found from %zu starts; giving up\n",
                     opt.problem_class.c_str(), goalless_starts);
        break;
      }
      continue;
    }
    ++set.candidates;
    if (regions[a] != regions[b]) {
      ++set.rejected_region;
      continue;
    }
    const Eigen::Vector3d pb = m.map->elevatedPosition(b);
    Problem p;
    p.start << pa, yaw(rng);
    p.goal << pb, yaw(rng);
    p.distance_m = (pb - pa).norm();
    ++verified;
    try {
      const PlanResult r = verifier.plan(p.start, p.goal);
      if (!r.exact) {
        ++set.rejected_verify;
        std::fprintf(stderr,
                     "  candidate %zu (%.1f m, (%.2f, %.2f, %.2f) to (%.2f, %.2f, %.2f)): no exact solution in %.1f "
                     "s, rejected\n",
                     verified, p.distance_m, pa.x(), pa.y(), pa.z(), pb.x(), pb.y(), pb.z(), opt.verify_time_s);
        continue;
      }
      p.verify_time_s = r.time_s;
      p.verify_length_m = r.length_m;
    } catch (const PlanningError& e) {
      ++set.rejected_snap;
      continue;
    }
    char name[32];
    std::snprintf(name, sizeof(name), "%s_%03zu", opt.problem_class.c_str(), set.problems.size());
    p.name = name;
    set.problems.push_back(p);
    std::fprintf(stderr, "  problem %zu/%zu: %.1f m, verified in %.2f s (path %.1f m)\n", set.problems.size(),
                 opt.count, p.distance_m, p.verify_time_s, p.verify_length_m);
  }
  // The set's unreachable queries: a start on the largest region, a goal on traversable ground of any other
  // region (a wall's top, a closed yard, a fragment of a scan), as many as the problems, when there is such
  // ground.
  std::vector<std::uint32_t> in_largest, elsewhere;
  for (std::uint32_t i : cand) (regions[i] == largest ? in_largest : elsewhere).push_back(i);
  for (std::size_t k = 0; k < opt.count && !elsewhere.empty(); ++k) {
    const std::uint32_t a = in_largest[std::uniform_int_distribution<std::size_t>(0, in_largest.size() - 1)(rng)];
    const std::uint32_t b = elsewhere[std::uniform_int_distribution<std::size_t>(0, elsewhere.size() - 1)(rng)];
    Problem u;
    u.start << m.map->elevatedPosition(a), yaw(rng);
    u.goal << m.map->elevatedPosition(b), yaw(rng);
    u.distance_m = (u.goal.head<3>() - u.start.head<3>()).norm();
    char name[40];
    std::snprintf(name, sizeof(name), "unreachable_%03zu", k);
    u.name = name;
    set.unreachable.push_back(u);
  }
  set.generation_s = since(t0);
  if (set.problems.size() < opt.count)
    std::fprintf(stderr, "problems: only %zu of %zu after %zu verified candidates\n", set.problems.size(), opt.count,
                 verified);
  return set;
}

ProblemSet loadOrGenerateProblems(const LoadedMap& m, const ProblemOptions& opt, const std::string& file,
                                  const std::string& default_file) {
  if (!file.empty() && fileExists(file)) {
    std::ifstream f(file);
    nlohmann::json j;
    try {
      f >> j;
    } catch (const std::exception& e) {
      throw IoError("cannot parse problems file " + file + ": " + e.what());
    }
    ProblemSet s = ProblemSet::fromJson(j);
    const double voxel = m.map->params().sampling_voxel_m, radius = m.map->params().neighbor_radius_m;
    if (!sameSource(s.map_source, m.source) || std::abs(s.voxel_m - voxel) > 1e-9 ||
        std::abs(s.radius_m - radius) > 1e-9)
      throw ParameterError("problems file " + file + " was made for " + s.map_source + " (d_s " +
                           std::to_string(s.voxel_m) + ", r_s " + std::to_string(s.radius_m) + "), not for " +
                           m.source);
    std::fprintf(stderr, "problems: %zu loaded from %s\n", s.problems.size(), file.c_str());
    return s;
  }
  ProblemSet s = generateProblems(m, opt);
  const std::string out = file.empty() ? default_file : file;
  writeJson(out, s.toJson());
  std::fprintf(stderr, "problems: %zu saved to %s\n", s.problems.size(), out.c_str());
  return s;
}

// ------------------------------------------------------------------------------------------------------------

std::vector<Eigen::Vector4d> densify(const SurfelPlanner& planner, const og::PathGeometric& path) {
  std::vector<Eigen::Vector4d> out;
  if (path.getStateCount() == 0) return out;
  const ob::SpaceInformationPtr& si = planner.simpleSetup()->getSpaceInformation();
  const auto* mv = dynamic_cast<const SurfelMotionValidator*>(si->getMotionValidator().get());
  const auto pose = [](const ob::State* s) {
    const auto* e = s->as<ElevationStateSpace::StateType>();
    return Eigen::Vector4d(e->getX(), e->getY(), e->getZ(), e->getYaw());
  };
  out.push_back(pose(path.getState(0)));
  ob::State* tmp = si->allocState();
  for (std::size_t k = 1; k < path.getStateCount(); ++k) {
    const ob::State* a = path.getState(k - 1);
    const ob::State* b = path.getState(k);
    const unsigned int n = mv ? mv->steps(a, b) : 20;
    for (unsigned int j = 1; j <= n; ++j) {
      planner.space()->interpolate(a, b, static_cast<double>(j) / n, tmp);
      out.push_back(pose(tmp));
    }
  }
  si->freeState(tmp);
  return out;
}

double polylineLength(const std::vector<Eigen::Vector4d>& states) {
  double len = 0.0;
  for (std::size_t k = 1; k < states.size(); ++k) len += (states[k].head<3>() - states[k - 1].head<3>()).norm();
  return len;
}

PhysicalCheck checkPhysical(const SurfelPlanner& planner, const std::vector<Eigen::Vector4d>& states,
                            const Eigen::Vector3d& start, const Eigen::Vector3d& goal, bool track,
                            double end_tolerance_m) {
  PhysicalCheck c;
  if (states.empty()) {
    c.reason = "empty";
    return c;
  }
  const SurfelMap& map = planner.traversability().map();
  const RobotModel& robot = planner.robot();
  SurfelValidityChecker checker(planner.simpleSetup()->getSpaceInformation());
  const double tan_tilt = std::tan(robot.maxTiltDeg() * kPi / 180.0);
  Eigen::Vector3d prev = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < states.size(); ++k) {
    const Eigen::Vector4d& s = states[k];
    const double hint = !track ? s.z() : k == 0 ? start.z() : prev.z();
    // The robot at (x, y, hint): inside a surfel's occupancy volume it is on that surfel (as the planner's own
    // validity check sees it); otherwise put it on the layer at x, y nearest to hint.
    Eigen::Vector3d p(s.x(), s.y(), hint);
    Validity v = checker.explain(p, s[3], false);
    if (v.reason == InvalidReason::OffSurface) {
      const SurfacePoint sp = map.surfaceNear(p, 1.0);
      c.index = k;
      if (!sp) {
        c.reason = "off_surface";
        return c;
      }
      p = sp.position;
      v = checker.explain(p, s[3], false);
    } else {
      const SurfacePoint occ = map.occupant(p);
      if (occ) p = occ.position;
    }
    c.index = k;
    if (!v) {
      c.reason = v.reason == InvalidReason::BodyCollision ? "body_collision"
                 : v.reason == InvalidReason::NonTraversable
                     ? "non_traversable (" + CostCritics::describe(v.failed_critics) + ")"
                     : "off_surface";
      return c;
    }
    const SurfacePoint sp{v.surfel, p, 0.0, 0.0};
    if (k > 0) {
      const double step = (sp.position.head<2>() - prev.head<2>()).norm();
      if (std::abs(sp.position.z() - prev.z()) > robot.max_step_m + step * tan_tilt) {
        c.reason = "layer_jump";
        return c;
      }
    } else if ((sp.position - start).norm() > end_tolerance_m) {
      c.reason = "wrong_start";
      return c;
    }
    prev = sp.position;
  }
  if ((prev - goal).norm() > end_tolerance_m) {
    c.index = states.size() - 1;
    c.reason = "wrong_goal";
    return c;
  }
  c.valid = true;
  c.reason = "ok";
  return c;
}

// ------------------------------------------------------------------------------------------------------------

namespace {
std::string cpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}
}  // namespace

nlohmann::json machineJson() {
  struct utsname un {};
  uname(&un);
  nlohmann::json m;
  m["cores"] = std::thread::hardware_concurrency();
  m["cpu"] = cpuModel();
#if defined(__clang__)
  m["compiler"] = std::string("Clang ") + __clang_version__;
#elif defined(__GNUC__)
  m["compiler"] = std::string("GCC ") + __VERSION__;
#endif
#ifdef NDEBUG
  m["build_type"] = "release (NDEBUG)";
#else
  m["build_type"] = "debug (assertions on)";
#endif
  m["os"] = std::string(un.sysname) + " " + un.release + " " + un.machine;
  m["surfel_nav"] = SURFEL_NAV_VERSION_STRING;
  m["ompl"] = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
              std::to_string(OMPL_PATCH_VERSION);
  std::ifstream load("/proc/loadavg");
  double l1 = 0.0;
  if (load >> l1) m["load_average_1min_at_start"] = l1;
  return m;
}

nlohmann::json experimentJson(const std::string& benchmark, int argc, char** argv, const LoadedMap& m) {
  nlohmann::json out;
  out["benchmark"] = benchmark;
  out["command"] = commandLine(argc, argv);
  out["machine"] = machineJson();
  out["map"] = m.describe();
  return out;
}

nlohmann::json problemSummary(const ProblemSet& problems, std::size_t count) {
  nlohmann::json pj = problems.toJson();
  pj.erase("problems");
  pj["count"] = count;
  return pj;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json numberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void writeText(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

namespace {

/// Each word of `s` that is an absolute path, relative to `root` (results name files relative to the
/// repository, never by a machine's absolute path: ../shared/data/real/x.pcd, benchmarks/results/...).
std::string relativeWords(const std::string& s, const std::filesystem::path& root) {
  std::string out;
  bool first = true;
  // An absolute path: "/" and a first component that exists here (not the "/" of "surfel / uniform").
  const auto isPath = [](const std::string& w) {
    if (w.size() < 2 || w[0] != '/') return false;
    std::error_code ec;
    return std::filesystem::exists(w.substr(0, w.find('/', 1)), ec);
  };
  const auto emit = [&](const std::string& w) {
    std::string r = w;
    if (isPath(w) && !root.empty()) {
      const std::string rel = std::filesystem::path(w).lexically_relative(root).generic_string();
      if (!rel.empty()) r = rel;
    }
    if (!first) out += ' ';
    out += r;
    first = false;
  };
  // Words split on single spaces, so a string keeps its spacing (and a path without spaces is one word).
  std::size_t b = 0;
  while (b <= s.size()) {
    const std::size_t e = std::min(s.find(' ', b), s.size());
    emit(s.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

nlohmann::json relativePaths(const nlohmann::json& j, const std::filesystem::path& root) {
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    return s.find('/') == std::string::npos ? j : nlohmann::json(relativeWords(s, root));
  }
  if (j.is_object() || j.is_array()) {
    nlohmann::json out = j;
    for (auto it = out.begin(); it != out.end(); ++it) *it = relativePaths(*it, root);
    return out;
  }
  return j;
}
}  // namespace

void writeJson(const std::string& path, const nlohmann::json& j) {
  writeText(path, relativePaths(j, repoRoot()).dump(2) + "\n");
}

void makeDirs(const std::string& dir) {
  if (dir.empty()) return;
  std::string cur;
  std::stringstream ss(dir);
  std::string part;
  if (dir[0] == '/') cur = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    cur += part + "/";
    if (mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) throw std::runtime_error("cannot create directory " + cur);
  }
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return out;
}

std::string commandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    std::string a = argv[i];
    if (i == 0) a = a.substr(a.find_last_of('/') + 1);
    s += a;
  }
  return s;
}

void quietOmpl() { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); }

}  // namespace bench
}  // namespace surfel_nav
