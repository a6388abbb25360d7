// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers

// bench_baselines: the elevation state space against two baselines built here from the same point cloud and
// planned with the same OMPL planner and time budget (paper Sec. IV-A):
//
//  - grid_2d: a 2-D occupancy grid as 2-D navigation stacks build it from a cloud: a cell is an obstacle when one
//    of its points lies between floor height and robot height above the lowest point of the cell; a cell with no
//    point is unknown, free by default as for Navigation2's planners (allow_unknown), or an obstacle
//    (--unknown obstacle). Planned in the elevation space's planar model (makePlanarSpace: SE2, Dubins or
//    Reeds-Shepp); the robot's footprint rectangle must cover free cells only.
//  - grid_2d_flat: the same grid with one floor for the whole map, the ground height at the start (a 2-D stack
//    that assumes the world is flat at the robot's height, as Navigation2's costmaps do): terrain rising more
//    than floor height above the start is an obstacle.
//  - elevation_grid: a 2.5-D elevation grid (DEM), one height per cell (the highest point; a cell without a point
//    and with at least 5 known 8-neighbours takes their highest, as DEMs fill small holes), a cell traversable
//    when the plane fitted to the heights within r_s tilts at most the robot's max tilt and no 8-neighbour
//    differs by more than its max step; planned in SE2 with the footprint on traversable cells.
//
// The grids' cell size defaults to d_s, or twice the cloud's mean point spacing when that is larger (so that a
// regularly sampled cloud leaves no empty cells by aliasing).
//
// Every method's path is then checked against the surfel map as the robot would drive it (bench_common's
// checkPhysical): each densely interpolated state, put on the surfel layer at its x, y nearest to the height the
// method believes (the cell height for the DEM, the state's z for the elevation state space; the 2-D grids know no
// height, so their robot stays on the surface it drives on, followed from the start), must be valid there for the
// robot, without layer jumps, and the path must end on the goal's layer.

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "bench_common.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/ompl/elevation_state_space.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace surfel_nav;
using namespace surfel_nav::bench;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Per-cell statistics of the cloud on a regular x-y grid.
struct Grid {
  double x0 = 0, y0 = 0, res = 0.2;
  int nx = 0, ny = 0;
  std::vector<float> zmin, zmax;
  std::vector<std::uint32_t> count;

  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx + ix; }
  int ixOf(double x) const { return static_cast<int>(std::floor((x - x0) / res)); }
  int iyOf(double y) const { return static_cast<int>(std::floor((y - y0) / res)); }
  /// Cell index of (x, y), or -1 outside.
  long cellOf(double x, double y) const {
    const int ix = ixOf(x), iy = iyOf(y);
    return inside(ix, iy) ? static_cast<long>(index(ix, iy)) : -1;
  }
};

Grid makeGrid(const std::vector<Eigen::Vector3d>& points, double res) {
  Grid g;
  g.res = res;
  Eigen::AlignedBox3d box;
  for (const auto& p : points)
    if (p.allFinite()) box.extend(p);
  g.x0 = box.min().x();
  g.y0 = box.min().y();
  g.nx = static_cast<int>(std::floor((box.max().x() - g.x0) / res)) + 1;
  g.ny = static_cast<int>(std::floor((box.max().y() - g.y0) / res)) + 1;
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny;
  g.zmin.assign(cells, std::numeric_limits<float>::infinity());
  g.zmax.assign(cells, -std::numeric_limits<float>::infinity());
  g.count.assign(cells, 0);
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const long c = g.cellOf(p.x(), p.y());
    if (c < 0) continue;
    g.zmin[c] = std::min(g.zmin[c], static_cast<float>(p.z()));
    g.zmax[c] = std::max(g.zmax[c], static_cast<float>(p.z()));
    ++g.count[c];
  }
  return g;
}

/// 2-D occupancy: free[c] = 1 for a known cell with no point in [floor + floor_h, floor + robot_h], where the
/// floor is the cell's lowest point (per_cell) or `z_ref` for every cell.
std::vector<std::uint8_t> occupancy2d(const Grid& g, const std::vector<Eigen::Vector3d>& points, double floor_h,
                                      double robot_h, bool per_cell, double z_ref, bool unknown_free) {
  std::vector<std::uint8_t> free(g.count.size(), 0);
  for (std::size_t c = 0; c < free.size(); ++c) free[c] = g.count[c] > 0 || unknown_free;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const long c = g.cellOf(p.x(), p.y());
    if (c < 0) continue;
    const double floor = per_cell ? g.zmin[c] : z_ref;
    const double h = p.z() - floor;
    if (h >= floor_h && h <= robot_h) free[c] = 0;
  }
  return free;
}

/// DEM traversability: known, tilt of the least-squares plane over the known cells within `radius` at most
/// max_tilt (as roll / pitch, like the surfel tilt critic), and no 8-neighbour height more than max_step away.
/// Fills cells without a point that have at least 5 known 8-neighbours with the highest of them (one pass).
void fillDemHoles(Grid& g) {
  std::vector<float> fill(g.count.size(), -std::numeric_limits<float>::infinity());
  std::vector<std::uint8_t> filled(g.count.size(), 0);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t c = g.index(ix, iy);
      if (g.count[c] > 0) continue;
      int known = 0;
      float zmax = -std::numeric_limits<float>::infinity(), zmin = std::numeric_limits<float>::infinity();
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || !g.inside(ix + dx, iy + dy)) continue;
          const std::size_t n = g.index(ix + dx, iy + dy);
          if (g.count[n] == 0) continue;
          ++known;
          zmax = std::max(zmax, g.zmax[n]);
          zmin = std::min(zmin, g.zmin[n]);
        }
      if (known >= 5) {
        fill[c] = zmax;
        g.zmin[c] = zmin;
        filled[c] = 1;
      }
    }
  for (std::size_t c = 0; c < filled.size(); ++c)
    if (filled[c]) {
      g.zmax[c] = fill[c];
      g.count[c] = 1;
    }
}

std::vector<std::uint8_t> demTraversable(const Grid& g, double radius, double max_tilt_deg, double max_step) {
  std::vector<std::uint8_t> ok(g.count.size(), 0);
  const int w = std::max(1, static_cast<int>(std::ceil(radius / g.res)));
  const double tan_tilt = std::tan(max_tilt_deg * kPi / 180.0);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      const std::size_t c = g.index(ix, iy);
      if (g.count[c] == 0) continue;
      const double h = g.zmax[c];
      bool step_ok = true;
      for (int dy = -1; dy <= 1 && step_ok; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!g.inside(ix + dx, iy + dy)) continue;
          const std::size_t n = g.index(ix + dx, iy + dy);
          if (g.count[n] > 0 && std::abs(g.zmax[n] - h) > max_step) {
            step_ok = false;
            break;
          }
        }
      if (!step_ok) continue;
      // Plane z = a x + b y + c over the window (centred coordinates).
      double sxx = 0, sxy = 0, syy = 0, sx = 0, sy = 0, sz = 0, sxz = 0, syz = 0, n = 0;
      for (int dy = -w; dy <= w; ++dy)
        for (int dx = -w; dx <= w; ++dx) {
          if (dx * dx + dy * dy > w * w || !g.inside(ix + dx, iy + dy)) continue;
          const std::size_t k = g.index(ix + dx, iy + dy);
          if (g.count[k] == 0) continue;
          const double x = dx * g.res, y = dy * g.res, z = g.zmax[k] - h;
          sxx += x * x, sxy += x * y, syy += y * y, sx += x, sy += y, sz += z, sxz += x * z, syz += y * z, n += 1;
        }
      if (n < 3) continue;
      Eigen::Matrix3d A;
      A << sxx, sxy, sx, sxy, syy, sy, sx, sy, n;
      const Eigen::Vector3d rhs(sxz, syz, sz);
      const Eigen::Vector3d abc = A.ldlt().solve(rhs);
      if (!abc.allFinite()) continue;
      if (std::abs(abc.x()) <= tan_tilt && std::abs(abc.y()) <= tan_tilt) ok[c] = 1;
    }
  return ok;
}

/// Valid when the footprint rectangle (length x width, centred on the state, along its heading) covers only
/// cells marked 1.
class GridValidityChecker : public ob::StateValidityChecker {
public:
  GridValidityChecker(const ob::SpaceInformationPtr& si, const Grid& g, const std::vector<std::uint8_t>& ok,
                      double length, double width)
      : ob::StateValidityChecker(si), g_(g), ok_(ok) {
    const double step = 0.5 * g.res;
    const int nl = std::max(1, static_cast<int>(std::ceil(length / step)));
    const int nw = std::max(1, static_cast<int>(std::ceil(width / step)));
    for (int i = 0; i <= nl; ++i)
      for (int j = 0; j <= nw; ++j)
        offsets_.emplace_back(-0.5 * length + length * i / nl, -0.5 * width + width * j / nw);
  }
  bool isValid(const ob::State* state) const override {
    if (!si_->satisfiesBounds(state)) return false;
    const auto* s = state->as<ob::SE2StateSpace::StateType>();
    const double c = std::cos(s->getYaw()), sn = std::sin(s->getYaw());
    for (const auto& o : offsets_) {
      const long k = g_.cellOf(s->getX() + c * o.x() - sn * o.y(), s->getY() + sn * o.x() + c * o.y());
      if (k < 0 || !ok_[k]) return false;
    }
    return true;
  }

private:
  const Grid& g_;
  const std::vector<std::uint8_t>& ok_;
  std::vector<Eigen::Vector2d> offsets_;
};

/// The result of one method on one problem.
struct Outcome {
  bool solved = false;  ///< exact solution in the method's own model
  bool physically_valid = false;
  std::string reason;      ///< why not solved / not valid ("ok" when valid)
  double length_m = kNaN;  ///< 3-D length along the surface points when valid, else the method's 2-D length
  double time_s = kNaN;
  std::vector<Eigen::Vector4d> states;  ///< x, y, z (surface / grid height + d_e), yaw
};

/// Plans with a grid baseline in SE2 (or Dubins / Reeds-Shepp) and returns the interpolated path with z hints.
Outcome planGrid(const Grid& g, const std::vector<std::uint8_t>& ok, bool use_zmax, const RobotModel& robot,
                 const std::string& planner, double time_s, const Eigen::Vector4d& start, const Eigen::Vector4d& goal) {
  Outcome out;
  // The elevation space's planar model: the same curves, and no OMPL 1.5.2 Dubins assertion to abort on.
  const std::shared_ptr<ob::SE2StateSpace> space = makePlanarSpace(robot.motion_model, robot.turning_radius_m);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.x0);
  bounds.setLow(1, g.y0);
  bounds.setHigh(0, g.x0 + g.nx * g.res);
  bounds.setHigh(1, g.y0 + g.ny * g.res);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ss.setStateValidityChecker(std::make_shared<GridValidityChecker>(si, g, ok, robot.length_m, robot.width_m));
  si->setStateValidityCheckingResolution(std::min(0.01, 0.5 * g.res / space->getMaximumExtent()));
  ob::ScopedState<ob::SE2StateSpace> s(space), t(space);
  s->setXY(start[0], start[1]);
  s->setYaw(start[3]);
  t->setXY(goal[0], goal[1]);
  t->setYaw(goal[3]);
  auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  obj->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));  // stop at the first solution
  ss.setOptimizationObjective(obj);
  ss.setStartAndGoalStates(s, t, 0.2);
  ss.setPlanner(allocatePlanner(si, planner));
  ss.setup();
  if (!si->isValid(s.get())) {
    out.reason = "start_blocked_in_grid";
    return out;
  }
  if (!si->isValid(t.get())) {
    out.reason = "goal_blocked_in_grid";
    return out;
  }
  const ob::PlannerStatus st = ss.solve(time_s);
  out.time_s = ss.getLastPlanComputationTime();
  if (st != ob::PlannerStatus::EXACT_SOLUTION) {
    out.reason = "not_solved";
    return out;
  }
  og::PathGeometric path = ss.getSolutionPath();
  og::PathSimplifier simplifier(si, ss.getGoal(), obj);
  simplifier.simplify(path, std::min(1.0, 0.2 * time_s + 0.05));
  out.solved = true;
  // Interpolate every motion_resolution_m with the grid's idea of the height.
  ob::State* tmp = si->allocState();
  for (std::size_t k = 0; k < path.getStateCount(); ++k) {
    const ob::State* b = path.getState(k);
    const ob::State* a = k ? path.getState(k - 1) : b;
    const double len = k ? si->distance(a, b) : 0.0;
    const int n = k ? std::max(1, static_cast<int>(std::ceil(len / robot.motion_resolution_m))) : 1;
    for (int j = k ? 1 : n; j <= n; ++j) {
      space->interpolate(a, b, static_cast<double>(j) / n, tmp);
      const auto* e = tmp->as<ob::SE2StateSpace::StateType>();
      const long c = g.cellOf(e->getX(), e->getY());
      const double z = c >= 0 && g.count[c] > 0 ? (use_zmax ? g.zmax[c] : g.zmin[c]) : kNaN;
      out.states.emplace_back(e->getX(), e->getY(), z + robot.elevation_m, e->getYaw());
    }
  }
  si->freeState(tmp);
  return out;
}

struct MethodStats {
  std::size_t problems = 0, solved = 0, valid = 0;
  std::vector<double> blocked;  ///< per problem: fraction of the cells with points that a grid cannot use
  std::map<std::string, std::size_t> reasons;
  std::vector<double> lengths;
};

}  // namespace

int main(int argc, char** argv) {
  MapOptions map_opt;
  ProblemOptions prob_opt;
  prob_opt.count = 10;
  std::string problems_file, out_dir = "bench_out", json_path, planner = "PRMstar", model_arg = "se2";
  double time_s = 5.0, grid_res = 0.0, floor_h = -1.0;
  std::uint64_t seed = 1;
  bool no_queries = false;
  std::string unknown = "free";

  CLI::App app{
      "The elevation state space against a 2-D occupancy grid (per-cell floor, and one flat floor) and a "
      "2.5-D elevation grid built from the same cloud, planned with the same OMPL planner and budget; every "
      "path checked against the surfel map (paper Sec. IV-A)."};
  addMapOptions(app, map_opt);
  addProblemOptions(app, prob_opt, problems_file);
  app.add_option("--time", time_s, "Planning time per problem and method [s] (each stops at its first exact solution)")
      ->capture_default_str();
  app.add_option("--planner", planner, "OMPL planner for every method")->capture_default_str();
  app.add_option("--model", model_arg, "Motion model for every method: se2, dubins, reeds_shepp")
      ->capture_default_str();
  app.add_option("--grid-resolution", grid_res,
                 "Cell size of the baseline grids [m] (default: d_s, or twice the mean point spacing if larger)");
  app.add_option("--floor-height", floor_h,
                 "2-D grid: points this far above the floor and up to the robot height are obstacles [m] (default: "
                 "the robot's ground clearance)");
  app.add_option("--unknown", unknown,
                 "2-D grids: cells without a point are 'free' (Navigation2's allow_unknown) or "
                 "'obstacle'")
      ->check(CLI::IsMember({"free", "obstacle"}))
      ->capture_default_str();
  app.add_flag("--no-scene-queries", no_queries, "Do not add the scene's own solvable queries to the problems");
  app.add_option("--seed", seed, "Seed of the problem generator and of OMPL")->capture_default_str();
  app.add_option("--out", out_dir, "Output directory")->capture_default_str();
  app.add_option("--json", json_path, "Summary JSON (default: OUT/baselines_<map>.json)");
  CLI11_PARSE(app, argc, argv);

  try {
    quietOmpl();
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
    prob_opt.seed = seed;
    if (!(time_s > 0.0)) throw ParameterError("--time must be > 0");
    const MotionModel model = parseMotionModel(model_arg);
    makeDirs(out_dir);

    LoadedMap m = loadMap(map_opt);
    m.robot.motion_model = model;
    const double spacing = 1.0 / std::sqrt(std::max(m.automatic.density_pts_per_m2, 1e-9));
    const double res = grid_res > 0.0 ? grid_res : std::max(m.map->params().sampling_voxel_m, 2.0 * spacing);
    const bool unknown_free = unknown == "free";
    const double floor = floor_h >= 0.0 ? floor_h : m.robot.groundClearance();

    // Problems: the scene's solvable queries, then random ones.
    std::vector<Problem> problems;
    if (!no_queries)
      for (const SceneQuery& q : m.queries)
        if (q.solvable) {
          Problem p;
          p.name = q.name;
          p.start = q.start;
          p.goal = q.goal;
          p.distance_m = (q.goal.head<3>() - q.start.head<3>()).norm();
          problems.push_back(p);
        }
    ProblemSet random;
    if (prob_opt.count > 0) {
      random = loadOrGenerateProblems(m, prob_opt, problems_file, out_dir + "/problems_" + slug(m.name) + ".json");
      for (const Problem& p : random.problems) problems.push_back(p);
    }
    if (problems.empty()) throw PlanningError("no problem to benchmark");

    PlannerOptions popt;
    popt.planner = planner;
    popt.time_s = time_s;
    SurfelPlanner ess(m.map, m.robot, popt);
    ess.simpleSetup()->getOptimizationObjective()->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));

    const auto t0 = std::chrono::steady_clock::now();
    const Grid grid = makeGrid(m.points, res);
    const std::vector<std::uint8_t> free2d =
        occupancy2d(grid, m.points, floor, m.robot.height_m, true, 0.0, unknown_free);
    Grid dem_grid = grid;
    fillDemHoles(dem_grid);
    const std::vector<std::uint8_t> dem =
        demTraversable(dem_grid, m.map->params().neighbor_radius_m, m.robot.maxTiltDeg(), m.robot.max_step_m);
    const double grid_build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t known = 0, free_cells = 0, dem_cells = 0, free_known = 0, dem_known = 0;
    for (std::size_t c = 0; c < grid.count.size(); ++c) {
      known += grid.count[c] > 0, free_cells += free2d[c], dem_cells += dem[c];
      free_known += grid.count[c] > 0 && free2d[c], dem_known += grid.count[c] > 0 && dem[c];
    }
    // Fraction of the cells with points that a grid cannot use (obstacle / not traversable).
    const auto blockedFraction = [&](const std::vector<std::uint8_t>& ok) {
      std::size_t usable = 0;
      for (std::size_t c = 0; c < grid.count.size(); ++c) usable += grid.count[c] > 0 && ok[c];
      return known ? 1.0 - static_cast<double>(usable) / static_cast<double>(known) : 0.0;
    };
    std::fprintf(
        stderr,
        "grids: %d x %d cells of %.2f m, %zu known; grid_2d free %zu, elevation_grid traversable %zu (%.2f s)\n",
        grid.nx, grid.ny, res, known, free_cells, dem_cells, grid_build_s);

    const std::vector<std::string> methods = {"elevation_state_space", "grid_2d", "grid_2d_flat", "elevation_grid"};
    std::map<std::string, MethodStats> stats;
    nlohmann::json per_problem = nlohmann::json::array();
    std::string csv = "map,problem,method,solved,physically_valid,reason,length_m,time_s\n";
    std::size_t skipped = 0;
    for (const Problem& p : problems) {
      SnappedPose s, g;
      try {
        s = ess.snap(p.start, "start");
        g = ess.snap(p.goal, "goal");
      } catch (const PlanningError& e) {
        ++skipped;
        std::fprintf(stderr, "  %s: skipped (%s)\n", p.name.c_str(), e.what());
        continue;
      }
      nlohmann::json pj;
      pj["problem"] = p.name;
      pj["distance_m"] = p.distance_m;
      for (const std::string& method : methods) {
        Outcome o;
        double blocked = 0.0;
        if (method == "elevation_state_space") {
          const PlanResult r = ess.plan(p.start, p.goal);
          o.solved = r.exact;
          o.time_s = r.time_s;
          o.reason = r.exact ? "" : "not_solved";
          o.states = r.states;
        } else if (method == "grid_2d") {
          o = planGrid(grid, free2d, false, m.robot, planner, time_s, s.pose, g.pose);
          blocked = blockedFraction(free2d);
        } else if (method == "grid_2d_flat") {
          const double z_ref = s.pose.z() - m.robot.elevation_m;  // ground under the start
          const std::vector<std::uint8_t> flat =
              occupancy2d(grid, m.points, floor, m.robot.height_m, false, z_ref, unknown_free);
          o = planGrid(grid, flat, false, m.robot, planner, time_s, s.pose, g.pose);
          blocked = blockedFraction(flat);
        } else {
          o = planGrid(dem_grid, dem, true, m.robot, planner, time_s, s.pose, g.pose);
          blocked = blockedFraction(dem);
        }
        if (o.solved) {
          // The 2-D grids have no height: their robot drives on whatever surface it is on (tracked from the start).
          const bool track = method == "grid_2d" || method == "grid_2d_flat";
          const PhysicalCheck c = checkPhysical(ess, o.states, s.pose.head<3>(), g.pose.head<3>(), track);
          o.physically_valid = c.valid;
          o.reason = c.reason;
          o.length_m = polylineLength(o.states);
        }
        MethodStats& st = stats[method];
        ++st.problems;
        st.solved += o.solved;
        st.valid += o.physically_valid;
        ++st.reasons[o.reason];
        if (method != "elevation_state_space") st.blocked.push_back(blocked);
        if (o.physically_valid) st.lengths.push_back(o.length_m);
        pj[method] = {{"solved", o.solved},
                      {"physically_valid", o.physically_valid},
                      {"reason", o.reason},
                      {"length_m", numberOrNull(o.length_m)},
                      {"time_s", numberOrNull(o.time_s)}};
        char line[256];
        std::snprintf(line, sizeof(line), "%s,%s,%s,%d,%d,\"%s\",%.3f,%.3f\n", m.name.c_str(), p.name.c_str(),
                      method.c_str(), o.solved, o.physically_valid, o.reason.c_str(), o.length_m, o.time_s);
        csv += line;
        std::fprintf(stderr, "  %-12s %-22s solved %d, physically valid %d (%s)\n", p.name.c_str(), method.c_str(),
                     o.solved, o.physically_valid, o.reason.c_str());
      }
      per_problem.push_back(pj);
    }

    nlohmann::json per_method = nlohmann::json::array();
    for (const std::string& method : methods) {
      const MethodStats& st = stats[method];
      nlohmann::json reasons = nlohmann::json::object();
      for (const auto& [r, n] : st.reasons) reasons[r] = n;
      per_method.push_back({{"method", method},
                            {"problems", st.problems},
                            {"solved", st.solved},
                            {"physically_valid", st.valid},
                            {"median_valid_length_m", numberOrNull(median(st.lengths))},
                            {"blocked_fraction", numberOrNull(median(st.blocked))},
                            {"outcomes", reasons}});
      std::fprintf(stderr, "%-22s problems %zu, solved %zu, physically valid %zu\n", method.c_str(), st.problems,
                   st.solved, st.valid);
    }
    const std::string base = out_dir + "/baselines_" + slug(m.name);
    writeText(base + "_runs.csv", csv);
    nlohmann::json out = experimentJson("bench_baselines", argc, argv, m);
    out["planner"] = planner;
    out["time_budget_s"] = time_s;
    out["model"] = toString(model);
    out["grid"] = {{"resolution_m", res},
                   {"floor_height_m", floor},
                   {"robot_height_m", m.robot.height_m},
                   {"unknown_cells", unknown_free ? "free" : "obstacle"},
                   {"cells_x", grid.nx},
                   {"cells_y", grid.ny},
                   {"known_cells", known},
                   {"grid_2d_free_cells", free_cells},
                   {"elevation_grid_traversable_cells", dem_cells},
                   {"build_s", grid_build_s}};
    out["scene_queries"] = !no_queries && m.is_scene;
    if (prob_opt.count > 0) {
      out["random_problems"] = problemSummary(random, random.problems.size());
    }
    out["skipped_problems"] = skipped;
    out["seed"] = seed;
    out["methods"] = per_method;
    out["per_problem"] = per_problem;
    out["runs_csv"] = base + "_runs.csv";
    const std::string json_out = json_path.empty() ? base + ".json" : json_path;
    writeJson(json_out, out);
    std::fprintf(stderr, "wrote %s\n", json_out.c_str());
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "bench_baselines: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_baselines: %s\n", e.what());
    return 1;
  }
  return 0;
}
