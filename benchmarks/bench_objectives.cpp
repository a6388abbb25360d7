// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers

// bench_objectives: PRM* with the path-length objective against SCOO (the integrated surfel cost, paper
// Sec. IV-C-1) and the combined objective (length + w SCOO), on the same verified random problems as
// bench_planners: median path length, median integrated surfel cost and their ratios to the length objective's,
// and, for one problem, both paths over the cost map (written as JSON for scripts/bench-plots).

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "bench_common.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/traversability.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace surfel_nav;
using namespace surfel_nav::bench;

namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// Top-down raster of the map: per cell the cost of the highest surfel in it (what one sees from above), rounded,
/// null where there is no surfel; -1 marks non-traversable surfels.
nlohmann::json costRaster(const SurfelMap& map, const Traversability& trav, double max_cells_per_side) {
  const Eigen::AlignedBox3d b = map.bounds();
  const double ds = map.params().sampling_voxel_m;
  const double extent = std::max(b.max().x() - b.min().x(), b.max().y() - b.min().y());
  const double res = std::max(ds, extent / max_cells_per_side);
  const int nx = static_cast<int>(std::ceil((b.max().x() - b.min().x()) / res)) + 1;
  const int ny = static_cast<int>(std::ceil((b.max().y() - b.min().y()) / res)) + 1;
  std::vector<double> top(static_cast<std::size_t>(nx) * ny, -std::numeric_limits<double>::infinity());
  std::vector<double> value(top.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::uint32_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3d p = map.elevatedPosition(i);
    const int ix = std::clamp(static_cast<int>((p.x() - b.min().x()) / res), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>((p.y() - b.min().y()) / res), 0, ny - 1);
    const std::size_t k = static_cast<std::size_t>(iy) * nx + ix;
    if (p.z() > top[k]) {
      top[k] = p.z();
      value[k] = trav.traversable(i) ? static_cast<double>(trav.cost(i)) : -1.0;
    }
  }
  nlohmann::json j;
  j["x0"] = b.min().x();
  j["y0"] = b.min().y();
  j["resolution_m"] = res;
  j["nx"] = nx;
  j["ny"] = ny;
  j["max_cost"] = trav.maxCost();
  nlohmann::json cells = nlohmann::json::array();
  for (double v : value)
    cells.push_back(std::isfinite(v) ? nlohmann::json(static_cast<int>(std::lround(v))) : nlohmann::json(nullptr));
  j["cost"] = std::move(cells);  // row-major, row iy = 0 first
  return j;
}

nlohmann::json xyPath(const std::vector<Eigen::Vector4d>& states) {
  nlohmann::json a = nlohmann::json::array();
  const std::size_t stride = std::max<std::size_t>(1, states.size() / 2000);
  for (std::size_t k = 0; k < states.size(); k += stride) a.push_back({states[k][0], states[k][1], states[k][2]});
  if (!states.empty() && (states.size() - 1) % stride != 0)
    a.push_back({states.back()[0], states.back()[1], states.back()[2]});
  return a;
}

struct Solution {
  bool exact = false;
  double length_m = 0.0, cost = 0.0;
  std::vector<Eigen::Vector4d> states;
};

struct Outcome {
  Solution raw;         ///< the planner's solution
  Solution simplified;  ///< after OMPL's PathSimplifier, as SurfelPlanner::plan() returns it by default
  double time_s = 0.0;
};

Solution measure(const SurfelPlanner& sp, const og::PathGeometric& path, const Eigen::Vector3d& goal, double tol) {
  Solution s;
  s.states = densify(sp, path);
  s.length_m = polylineLength(s.states);
  s.cost = sp.pathCost(s.states);
  s.exact = !s.states.empty() && (s.states.back().head<3>() - goal).norm() < tol + 1e-9;
  return s;
}

/// SurfelPlanner::plan() step by step, keeping the solution before and after simplification.
Outcome planOne(SurfelPlanner& sp, const Problem& p, double time_s) {
  Outcome out;
  SnappedPose s, g;
  try {
    s = sp.snap(p.start, "start");
    g = sp.snap(p.goal, "goal");
  } catch (const PlanningError&) {
    return out;
  }
  const std::shared_ptr<og::SimpleSetup>& ss = sp.simpleSetup();
  const ob::SpaceInformationPtr& si = ss->getSpaceInformation();
  ss->clear();
  ob::ScopedState<ElevationStateSpace> a(sp.space()), b(sp.space());
  a->setXYZYaw(s.pose[0], s.pose[1], s.pose[2], s.pose[3]);
  b->setXYZYaw(g.pose[0], g.pose[1], g.pose[2], g.pose[3]);
  ss->setStartAndGoalStates(a, b, sp.options().goal_tolerance_m);
  ss->setPlanner(allocatePlanner(si, sp.options().planner));
  ss->setup();
  const ob::PlannerStatus status = ss->solve(time_s);
  out.time_s = ss->getLastPlanComputationTime();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return out;
  og::PathGeometric path = ss->getSolutionPath();
  out.raw = measure(sp, path, g.pose.head<3>(), sp.options().goal_tolerance_m);
  og::PathSimplifier simplifier(si, ss->getGoal(), ss->getOptimizationObjective());
  simplifier.simplify(path, std::min(1.0, 0.2 * time_s + 0.05));  // as SurfelPlanner::plan()
  out.simplified = measure(sp, path, g.pose.head<3>(), sp.options().goal_tolerance_m);
  return out;
}

/// Medians of one objective's results, and its ratios to the reference (length) objective on the problems all
/// objectives solved exactly.
nlohmann::json summarise(const std::vector<std::vector<Outcome>>& results, std::size_t o, std::size_t ref,
                         const std::vector<std::size_t>& common, bool simplified) {
  const auto pick = [&](std::size_t obj, std::size_t i) -> const Solution& {
    return simplified ? results[obj][i].simplified : results[obj][i].raw;
  };
  std::vector<double> len, cost, cpm, len_common, cost_common, len_ratio, cost_ratio;
  std::size_t exact = 0;
  for (std::size_t i = 0; i < results[o].size(); ++i) {
    const Solution& r = pick(o, i);
    if (!r.exact) continue;
    ++exact;
    len.push_back(r.length_m);
    cost.push_back(r.cost);
    cpm.push_back(r.cost / std::max(r.length_m, 1e-9));
  }
  for (std::size_t i : common) {
    const Solution& r = pick(o, i);
    const Solution& base = pick(ref, i);
    len_common.push_back(r.length_m);
    cost_common.push_back(r.cost);
    len_ratio.push_back(r.length_m / std::max(base.length_m, 1e-9));
    if (base.cost > 0.0) cost_ratio.push_back(r.cost / base.cost);
  }
  nlohmann::json j;
  j["problems"] = results[o].size();
  j["exact"] = exact;
  j["median_length_m"] = numberOrNull(median(len));
  j["median_cost"] = numberOrNull(median(cost));
  j["median_cost_per_m"] = numberOrNull(median(cpm));
  j["common_problems"] = common.size();
  j["median_length_m_common"] = numberOrNull(median(len_common));
  j["median_cost_common"] = numberOrNull(median(cost_common));
  j["median_length_ratio_vs_length"] = numberOrNull(median(len_ratio));
  j["median_cost_ratio_vs_length"] = numberOrNull(median(cost_ratio));
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  MapOptions map_opt;
  ProblemOptions prob_opt;
  prob_opt.count = 100;
  std::string problems_file, out_dir = "bench_out", json_path, objectives_arg = "length,cost,combined",
                             planner = "PRMstar";
  double time_s = 5.0, cost_weight = PlannerOptions{}.cost_weight;
  std::uint64_t seed = 1;
  int example = -1;

  CLI::App app{
      "PRM* with the length objective against SCOO (integrated surfel cost) and the combined objective "
      "on the same verified random problems (paper Sec. IV-C-1): median length, median cost, their ratios; "
      "one problem's paths over the cost map for scripts/bench-plots."};
  addMapOptions(app, map_opt);
  addProblemOptions(app, prob_opt, problems_file);
  app.add_option("--time", time_s, "Planning time per problem and objective [s]")->capture_default_str();
  app.add_option("--planner", planner, "OMPL planner")->capture_default_str();
  app.add_option("--objectives", objectives_arg, "Comma-separated: length, cost, combined")->capture_default_str();
  app.add_option("--cost-weight", cost_weight, "Weight of SCOO in the combined objective (per cost unit)")
      ->capture_default_str();
  app.add_option("--example", example, "Problem drawn in the picture (default: the largest cost reduction)");
  app.add_option("--seed", seed, "Seed of the problem generator and of OMPL")->capture_default_str();
  app.add_option("--out", out_dir, "Output directory")->capture_default_str();
  app.add_option("--json", json_path, "Summary JSON (default: OUT/objectives_<map>.json)");
  CLI11_PARSE(app, argc, argv);

  try {
    quietOmpl();
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
    prob_opt.seed = seed;
    std::vector<ObjectiveKind> objectives;
    for (const std::string& o : splitList(objectives_arg)) objectives.push_back(parseObjective(o));
    if (objectives.empty()) throw ParameterError("no objective given");
    if (!(time_s > 0.0)) throw ParameterError("--time must be > 0");
    makeDirs(out_dir);

    const LoadedMap m = loadMap(map_opt);
    const ProblemSet problems =
        loadOrGenerateProblems(m, prob_opt, problems_file, out_dir + "/problems_" + slug(m.name) + ".json");
    const std::size_t n = problems.problems.size();
    if (n == 0) throw PlanningError("no problem to benchmark");

    // results[objective][problem]: the planner's solution, and the same solution simplified as
    // SurfelPlanner::plan() does by default (PlannerOptions::simplify).
    std::vector<std::vector<Outcome>> results(objectives.size());
    std::string csv = "map,objective,problem,variant,exact,length_m,cost,cost_per_m,time_s\n";
    for (std::size_t o = 0; o < objectives.size(); ++o) {
      PlannerOptions popt;
      popt.planner = planner;
      popt.objective = objectives[o];
      popt.cost_weight = cost_weight;
      popt.time_s = time_s;
      SurfelPlanner sp(m.map, m.robot, popt);
      for (std::size_t i = 0; i < n; ++i) {
        Outcome r = planOne(sp, problems.problems[i], time_s);
        for (const auto& [variant, sol] : {std::pair<const char*, const Solution*>{"planner", &r.raw},
                                           std::pair<const char*, const Solution*>{"simplified", &r.simplified}}) {
          char line[256];
          std::snprintf(line, sizeof(line), "%s,%s,%zu,%s,%d,%.3f,%.1f,%.3f,%.3f\n", m.name.c_str(),
                        toString(objectives[o]).c_str(), i, variant, sol->exact, sol->length_m, sol->cost,
                        sol->length_m > 0 ? sol->cost / sol->length_m : 0.0, r.time_s);
          csv += line;
        }
        std::fprintf(stderr, "  %-8s problem %zu: %s, length %.1f m, cost %.0f (simplified: %.1f m, %.0f)\n",
                     toString(objectives[o]).c_str(), i, r.raw.exact ? "exact" : "not exact", r.raw.length_m,
                     r.raw.cost, r.simplified.length_m, r.simplified.cost);
        results[o].push_back(std::move(r));
      }
    }

    // Paired comparison over the problems every objective solved exactly.
    std::vector<std::size_t> common;
    for (std::size_t i = 0; i < n; ++i) {
      bool all = true;
      for (const auto& per : results) all = all && per[i].raw.exact;
      if (all) common.push_back(i);
    }
    const auto length_index = std::find(objectives.begin(), objectives.end(), ObjectiveKind::Length);
    const std::size_t ref =
        length_index == objectives.end() ? 0 : static_cast<std::size_t>(length_index - objectives.begin());

    nlohmann::json per_objective = nlohmann::json::array();
    for (std::size_t o = 0; o < objectives.size(); ++o) {
      nlohmann::json j = summarise(results, o, ref, common, false);
      j["objective"] = toString(objectives[o]);
      j["planner"] = planner;
      j["time_budget_s"] = time_s;
      j["simplified"] = summarise(results, o, ref, common, true);
      per_objective.push_back(j);
      std::fprintf(stderr,
                   "%-8s exact %s/%zu, median length %s m, median cost %s; on %zu common: length x%s, cost x%s "
                   "(simplified: x%s, x%s)\n",
                   toString(objectives[o]).c_str(), j["exact"].dump().c_str(), n, j["median_length_m"].dump().c_str(),
                   j["median_cost"].dump().c_str(), common.size(), j["median_length_ratio_vs_length"].dump().c_str(),
                   j["median_cost_ratio_vs_length"].dump().c_str(),
                   j["simplified"]["median_length_ratio_vs_length"].dump().c_str(),
                   j["simplified"]["median_cost_ratio_vs_length"].dump().c_str());
    }

    // The example: the given problem, else the largest relative cost reduction of SCOO over length.
    const auto cost_index = std::find(objectives.begin(), objectives.end(), ObjectiveKind::Cost);
    std::size_t ex = common.empty() ? 0 : common.front();
    if (example >= 0 && static_cast<std::size_t>(example) < n) {
      ex = static_cast<std::size_t>(example);
    } else if (cost_index != objectives.end() && !common.empty()) {
      const std::size_t co = static_cast<std::size_t>(cost_index - objectives.begin());
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i : common) {
        const double ratio = results[co][i].raw.cost / std::max(results[ref][i].raw.cost, 1e-9);
        if (ratio < best) best = ratio, ex = i;
      }
    }
    Traversability trav(m.map, m.robot);
    nlohmann::json picture;
    picture["map"] = m.name;
    picture["problem"] = ex;
    picture["start"] = {problems.problems[ex].start[0], problems.problems[ex].start[1]};
    picture["goal"] = {problems.problems[ex].goal[0], problems.problems[ex].goal[1]};
    picture["raster"] = costRaster(*m.map, trav, 400.0);
    picture["paths"] = nlohmann::json::object();
    for (std::size_t o = 0; o < objectives.size(); ++o) {
      const Outcome& r = results[o][ex];
      picture["paths"][toString(objectives[o])] = {
          {"exact", r.raw.exact}, {"length_m", r.raw.length_m}, {"cost", r.raw.cost}, {"xyz", xyPath(r.raw.states)}};
      picture["simplified_paths"][toString(objectives[o])] = {{"exact", r.simplified.exact},
                                                              {"length_m", r.simplified.length_m},
                                                              {"cost", r.simplified.cost},
                                                              {"xyz", xyPath(r.simplified.states)}};
    }
    const std::string base = out_dir + "/objectives_" + slug(m.name);
    writeJson(base + "_example.json", picture);
    writeText(base + "_runs.csv", csv);

    nlohmann::json out = experimentJson("bench_objectives", argc, argv, m);
    out["problems"] = problemSummary(problems, n);
    out["cost_weight"] = cost_weight;
    out["planner"] = planner;
    out["time_budget_s"] = time_s;
    out["seed"] = seed;
    out["example_file"] = base + "_example.json";
    out["runs_csv"] = base + "_runs.csv";
    out["objectives"] = per_objective;
    const std::string json_out = json_path.empty() ? base + ".json" : json_path;
    writeJson(json_out, out);
    std::fprintf(stderr, "wrote %s\n", json_out.c_str());
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "bench_objectives: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_objectives: %s\n", e.what());
    return 1;
  }
  return 0;
}
