// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/ompl/planning.hpp"

#include "surfel_nav/errors.hpp"

namespace surfel_nav {
namespace {

ParameterInfo entry(std::string key, ParameterKind kind, std::string unit, double min, bool min_open,
                    std::string meaning) {
  ParameterInfo p;
  p.key = std::move(key);
  p.kind = kind;
  p.unit = std::move(unit);
  p.min = min;
  p.min_open = min_open;
  p.meaning = std::move(meaning);
  return p;
}

ParameterInfo choice(std::string key, std::string choices, std::string meaning) {
  ParameterInfo p = entry(std::move(key), ParameterKind::Choice, "", 0.0, false, std::move(meaning));
  p.choices = std::move(choices);
  return p;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

const std::vector<ParameterInfo>& plannerParameterTable() {
  static const std::vector<ParameterInfo> table = [] {
    using K = ParameterKind;
    std::vector<ParameterInfo> t;
    t.push_back(choice("planner.planner", joined(plannerNames()),
                       "OMPL planner by name, case-insensitive (see `surfel_nav_plan`): RRTConnect stops at its "
                       "first solution, the optimizing planners (PRMstar, RRTstar, BITstar, ...) use the whole "
                       "`time_s`"));
    t.push_back(choice("planner.objective", "length, cost, combined",
                       "what the optimizing planners and the simplification minimise: `length`, `cost` (SCOO, the "
                       "surfel cost along the path, cost·m) or `combined` (length + `cost_weight` × cost)"));
    t.push_back(entry("planner.cost_weight", K::Real, "m per cost·m", 0.0, false,
                      "weight of SCOO in `combined`: 1 m over ground of cost M counts like a 4 m detour"));
    t.push_back(entry("planner.time_s", K::Real, "s", 0.0, false, "planning time budget (0: set up, do not plan)"));
    t.push_back(entry("planner.surfel_sampling", K::Flag, "", 0.0, false,
                      "sample states on traversable surfels (the paper's SVSS); false: OMPL's uniform sampling"));
    t.push_back(entry("planner.cost_weighted_sampling", K::Flag, "", 0.0, false, "sample cheap surfels more often"));
    t.push_back(entry("planner.restrict_to_start_region", K::Flag, "", 0.0, false,
                      "sample only the connected region of the start and the goal"));
    t.push_back(entry("planner.refuse_unreachable", K::Flag, "", 0.0, false,
                      "answer at once, without planning, when the start and the goal are in different connected "
                      "regions (no motion joins them), naming the reachable surface nearest to the goal"));

    t.push_back(entry("planner.guide_sampling_fraction", K::Real, "", 0.0, false,
                      "fraction of the surfel samples drawn from a tube around the shortest chain of surfels from "
                      "the start to the goal, with its heading: just past how far the tree has got along it for "
                      "the planners that grow one tree from the start (RRT, RRTstar, InformedRRTstar, TRRT, "
                      "BITstar), the whole tube for the roadmaps (PRM, PRMstar): reaches goals at dead ends, behind "
                      "narrow openings, along strips, up spiral ramps and between levels"));
    t.back().max = 1.0;
    t.back().max_open = true;
    t.push_back(entry("planner.guide_radius_m", K::Real, "m", 0.0, true,
                      "radius of that tube around the chain, along the joins that leave no seam between the "
                      "surfels (a strip beside the chain that only a seam joins to it stays out)"));
    t.push_back(entry("planner.guide_window_m", K::Real, "m", 0.0, true,
                      "how far past the tree's furthest point along the chain the tube's samples reach"));
    t.push_back(entry("planner.range_m", K::Real, "m", 0.0, false,
                      "longest motion a tree planner adds at once (OMPL's `range`, for RRT, RRTConnect, RRTstar, "
                      "...); 0: automatic, for the RRT family 20 d_s (or a fifth of the map's extent, OMPL's choice, "
                      "where shorter), for the others OMPL's choice"));
    t.push_back(entry("planner.snap_tolerance_m", K::Real, "m", 0.0, true,
                      "how far the start and goal may be from traversable ground"));
    t.push_back(entry("planner.goal_tolerance_m", K::Real, "m", 0.0, true,
                      "a solution is exact when it ends this close to the goal (the paper's 0.2 m)"));
    t.push_back(entry("planner.goal_heading_tolerance_deg", K::Real, "deg", 0.0, false,
                      "and, to be exact, with a heading within ± this of the goal's (180: any heading, the "
                      "paper's goal; for Dubins and Reeds-Shepp robots a parking tolerance such as 15)"));
    t.back().max = 180.0;
    t.push_back(entry("planner.simplify", K::Flag, "", 0.0, false,
                      "shortcut and smooth exact solutions (a fixed amount of work after `time_s`)"));
    return t;
  }();
  return table;
}

const ParameterInfo& plannerParameterInfo(const std::string& key) {
  for (const ParameterInfo& p : plannerParameterTable())
    if (p.key == key) return p;
  throw ParameterError("unknown parameter '" + key + "'");
}

}  // namespace surfel_nav
