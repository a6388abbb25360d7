// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The parameter table (surfel_nav/map/parameters.hpp, plannerParameterTable()): one entry per parameter, and
// the validators of the map, the robot, the critics and the planner refuse exactly what it says.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/parameters.hpp"
#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/map/surfel_map_params.hpp"
#include "surfel_nav/ompl/planning.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

std::vector<ParameterInfo> allEntries() {
  std::vector<ParameterInfo> all = mapParameterTable();
  for (const auto* t : {&robotParameterTable(), &plannerParameterTable()}) all.insert(all.end(), t->begin(), t->end());
  return all;
}

TEST(Parameters, EveryKeyIsDescribedOnceWithAMeaning) {
  std::set<std::string> keys;
  for (const ParameterInfo& p : allEntries()) {
    EXPECT_TRUE(keys.insert(p.key).second) << p.key << " is in the tables twice";
    EXPECT_FALSE(p.meaning.empty()) << p.key;
    EXPECT_EQ(p.meaning.find("Default"), std::string::npos) << p.key << ": a default belongs to the struct";
    const std::string section = p.key.substr(0, p.key.find('.'));
    EXPECT_TRUE(section == "map" || section == "robot" || section == "planner") << p.key;
    if (p.kind == ParameterKind::Choice) {
      EXPECT_FALSE(p.choices.empty()) << p.key;
    }
  }
  EXPECT_EQ(parameterInfo("map.sampling_voxel_m").symbol, "d_s");
  EXPECT_THROW(parameterInfo("map.no_such_key"), ParameterError);
}

TEST(Parameters, AcceptedValuesAreWhatTheTableSays) {
  const ParameterInfo& ds = parameterInfo("map.sampling_voxel_m");
  EXPECT_EQ(ds.accepted(), ">= 0.001");
  EXPECT_TRUE(ds.accepts(0.001));
  EXPECT_FALSE(ds.accepts(0.0009));
  EXPECT_FALSE(ds.accepts(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(ds.accepts(2e5));  // beyond the largest map extent
  EXPECT_EQ(parameterInfo("map.ransac_confidence").accepted(), "in (0, 1)");
  EXPECT_EQ(parameterInfo("map.min_neighbors").accepted(), ">= 3");
  EXPECT_FALSE(parameterInfo("map.min_neighbors").accepts(3.5));  // an integer
  EXPECT_EQ(parameterInfo("robot.length_m").accepted(), "> 0");
  EXPECT_EQ(parameterInfo("map.plane_fit").accepted(), "ransac or pca");
}

TEST(Parameters, ValidatorsRefuseWithTheTablesKeyAndRange) {
  using test::expectThrowsWith;
  SurfelMapParams m;
  m.sampling_voxel_m = 0.0005;
  expectThrowsWith<ParameterError>("d_s below 1 mm", [&] { m.validate(); }, {"map.sampling_voxel_m", ">= 0.001"});
  m = SurfelMapParams{};
  m.neighbor_radius_m = 2e5;
  expectThrowsWith<ParameterError>("r_s beyond the extent", [&] { m.validate(); },
                                   {"map.neighbor_radius_m", "largest map extent"});
  m = SurfelMapParams{};
  m.ransac_confidence = 1.0;
  expectThrowsWith<ParameterError>("confidence 1", [&] { m.validate(); }, {"map.ransac_confidence", "in (0, 1)"});
  m = SurfelMapParams{};
  m.preprocess.sor_stddev = 0.0;  // unused while sor_k = 0
  EXPECT_NO_THROW(m.validate());
  m.preprocess.sor_k = 8;
  expectThrowsWith<ParameterError>("sor_stddev 0 in use", [&] { m.validate(); }, {"map.preprocess.sor_stddev"});

  CriticParams c;
  c.tilt_deg = {-1.0, 20.0};  // critics are >= 0: a negative bound means nothing
  expectThrowsWith<ParameterError>("negative tilt bound", [&] { CostCritics{c}; }, {"robot.critics.tilt_deg"});
  c = CriticParams{};
  c.w_clearance = -0.5;
  expectThrowsWith<ParameterError>("negative weight", [&] { CostCritics{c}; }, {"robot.critics.w_clearance", ">= 0"});

  RobotModel r;
  r.width_m = 0.0;
  expectThrowsWith<ParameterError>("zero width", [&] { r.validate(); }, {"robot.width_m", "> 0"});
}

TEST(Parameters, EveryDefaultIsAccepted) {
  EXPECT_NO_THROW(SurfelMapParams{}.validate());
  EXPECT_NO_THROW(RobotModel{}.validate());
  const PlannerOptions o;
  for (const auto& [key, v] : {std::pair<const char*, double>{"planner.time_s", o.time_s},
                               {"planner.cost_weight", o.cost_weight},
                               {"planner.snap_tolerance_m", o.snap_tolerance_m},
                               {"planner.goal_tolerance_m", o.goal_tolerance_m}})
    for (const ParameterInfo& p : plannerParameterTable())
      if (p.key == key) {
        EXPECT_TRUE(p.accepts(v)) << key;
      }
}

}  // namespace
}  // namespace surfel_nav
