// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// ElevationStateSpace, samplers, validity and motion checking against terrain with known answers.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <limits>
#include <random>
#include <typeinfo>

#include "surfel_nav/map/preprocess.hpp"
#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/ompl/surfel_samplers.hpp"
#include "test_util.hpp"

namespace ob = ompl::base;

namespace surfel_nav {
namespace {

// OMPL's generators are seeded from one fixed seed (set before any RNG exists), so a run is repeatable and a
// failure can be reproduced.
const bool kSeeded = [] {
  ompl::RNG::setSeed(20261213);
  return true;
}();

double hill(double x, double y) { return 0.9 * std::sin(x / 3.0) * std::cos(y / 4.0); }

std::shared_ptr<const SurfelMap> hillMap() {
  static const auto map =
      std::make_shared<const SurfelMap>(SurfelMap::build(test::heightField(-10, 10, -10, 10, 0.1, hill, 0.01)));
  return map;
}

/// Road (z = 0) under a deck at z = 5 spanning x in [-6, 6], y in [-2, 2].
std::shared_ptr<const SurfelMap> deckMap() {
  static const auto map = [] {
    auto pts = test::heightField(
        -12, 12, -12, 12, 0.1, [](double, double) { return 0.0; }, 0.005, 3);
    const auto deck = test::heightField(
        -6, 6, -2, 2, 0.1, [](double, double) { return 5.0; }, 0.005, 4);
    pts.insert(pts.end(), deck.begin(), deck.end());
    return std::make_shared<const SurfelMap>(SurfelMap::build(pts));
  }();
  return map;
}

struct Fixture {
  explicit Fixture(std::shared_ptr<const SurfelMap> map, RobotModel robot = {}, PlannerOptions opt = {})
      : planner(std::move(map), robot, opt), si(planner.simpleSetup()->getSpaceInformation()) {
    si->setup();
  }
  ob::ScopedState<ElevationStateSpace> state(double x, double y, double z, double yaw = 0.0) {
    ob::ScopedState<ElevationStateSpace> s(planner.space());
    s->setXYZYaw(x, y, z, yaw);
    return s;
  }
  SurfelPlanner planner;
  ob::SpaceInformationPtr si;
};

class EveryModel : public ::testing::TestWithParam<MotionModel> {};

TEST_P(EveryModel, PassesOmplSanityChecks) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  RobotModel robot;
  robot.motion_model = GetParam();
  Fixture f(hillMap(), robot);
  EXPECT_NO_THROW(f.planner.space()->sanityChecks());
  EXPECT_NO_THROW(f.si->getStateSpace()->as<ElevationStateSpace>()->sanityChecks());
  EXPECT_TRUE(f.planner.space()->hasDefaultProjection());
  EXPECT_EQ(f.planner.space()->getDefaultProjection()->getDimension(), 2u);
}

TEST_P(EveryModel, InterpolationFollowsTheTerrainAndKeepsTheEnds) {
  RobotModel robot;
  robot.motion_model = GetParam();
  robot.turning_radius_m = 2.0;
  Fixture f(hillMap(), robot);
  const double de = robot.elevation_m;
  const auto z = [&](double x, double y) {  // elevated layer over the analytic hill: h + d_e / n_z
    const double gx = 0.9 / 3.0 * std::cos(x / 3.0) * std::cos(y / 4.0),
                 gy = -0.9 / 4.0 * std::sin(x / 3.0) * std::sin(y / 4.0);
    return hill(x, y) + de * std::sqrt(1.0 + gx * gx + gy * gy);
  };
  auto a = f.state(-7.0, -5.0, z(-7.0, -5.0), 0.3), b = f.state(6.0, 4.0, z(6.0, 4.0), 1.2);
  auto s = f.state(0, 0, 0);
  double max_off_line = 0.0;
  for (int k = 1; k < 20; ++k) {
    const double t = k / 20.0;
    f.planner.space()->interpolate(a.get(), b.get(), t, s.get());
    EXPECT_NEAR(s->getZ(), z(s->getX(), s->getY()), 0.03) << t;
    max_off_line = std::max(max_off_line, std::abs(s->getZ() - (a->getZ() + t * (b->getZ() - a->getZ()))));
    EXPECT_TRUE(f.si->isValid(s.get())) << t;
  }
  EXPECT_GT(max_off_line, 0.3);  // not a straight line in z
  f.planner.space()->interpolate(a.get(), b.get(), 0.0, s.get());
  EXPECT_TRUE(f.planner.space()->equalStates(s.get(), a.get()));
  f.planner.space()->interpolate(a.get(), b.get(), 1.0, s.get());
  EXPECT_TRUE(f.planner.space()->equalStates(s.get(), b.get()));
  // Aliasing: interpolating into the source state works as OMPL requires.
  auto c = a;
  f.planner.space()->interpolate(c.get(), b.get(), 0.5, c.get());
  f.planner.space()->interpolate(a.get(), b.get(), 0.5, s.get());
  EXPECT_TRUE(f.planner.space()->equalStates(s.get(), c.get()));
}

TEST_P(EveryModel, SerializationRoundTrips) {
  RobotModel robot;
  robot.motion_model = GetParam();
  Fixture f(hillMap(), robot);
  auto a = f.state(1.5, -2.25, 0.75, -0.5), b = f.state(0, 0, 0);
  std::vector<char> buf(f.planner.space()->getSerializationLength());
  f.planner.space()->serialize(buf.data(), a.get());
  f.planner.space()->deserialize(b.get(), buf.data());
  EXPECT_TRUE(f.planner.space()->equalStates(a.get(), b.get()));
}

TEST_P(EveryModel, StatesInOneAllocationReadAndCopyAsOmplsOwn) {
  // allocState() puts a state's parts in one block and copyState() copies its four values directly: OMPL's
  // own ways to a state's values (the compound copy, copyToReals, value addresses) must see the same doubles.
  RobotModel robot;
  robot.motion_model = GetParam();
  Fixture f(hillMap(), robot);
  const auto& space = f.planner.space();
  ob::State *a = space->allocState(), *b = space->allocState(), *c = space->allocState();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coord(-3.0, 3.0), yaw(-M_PI, M_PI);
  std::vector<double> reals;
  for (int k = 0; k < 200; ++k) {
    a->as<ElevationStateSpace::StateType>()->setXYZYaw(coord(rng), coord(rng), coord(rng), yaw(rng));
    space->copyState(b, a);
    space->CompoundStateSpace::copyState(c, a);
    const auto* sa = a->as<ElevationStateSpace::StateType>();
    const std::vector<double> want{sa->getX(), sa->getY(), sa->getYaw(), sa->getZ()};
    for (const ob::State* s : {b, c}) {
      space->copyToReals(reals, s);
      ASSERT_EQ(reals, want) << k;
      for (unsigned int i = 0; i < 4; ++i)
        ASSERT_EQ(*space->getValueAddressAtIndex(const_cast<ob::State*>(s), i), want[i]);
    }
    ASSERT_TRUE(space->equalStates(b, c));
  }
  for (ob::State* s : {a, b, c}) space->freeState(s);
}

INSTANTIATE_TEST_SUITE_P(Models, EveryModel,
                         ::testing::Values(MotionModel::SE2, MotionModel::Dubins, MotionModel::ReedsShepp));

// ---- the Dubins model: surfel_nav's own Dubins curve (OMPL 1.5's asserts abort the process) -----------------

/// The SE2 part of a Dubins elevation space, and SE2 states of it.
struct DubinsSe2 {
  explicit DubinsSe2(double rho)
      : f(hillMap(),
          [rho] {
            RobotModel r;
            r.motion_model = MotionModel::Dubins;
            r.turning_radius_m = rho;
            return r;
          }()),
        se2(f.planner.space()->getSubspace(0)) {}
  ob::ScopedState<ob::SE2StateSpace> state(double x, double y, double yaw) const {
    ob::ScopedState<ob::SE2StateSpace> s(se2);
    s->setXY(x, y);
    s->setYaw(yaw);
    return s;
  }
  Fixture f;
  ob::StateSpacePtr se2;
};

/// Walks the curve from a to b in steps of about 1 cm: it must end at b, its length must be the distance, and
/// its heading may turn by at most 1/rho per metre.
void expectDubinsCurve(const DubinsSe2& d, const ob::State* a, const ob::State* b, double rho) {
  const double length = d.se2->distance(a, b);
  ASSERT_TRUE(std::isfinite(length));
  const int steps = std::max(2, static_cast<int>(length / 0.01));
  auto prev = d.state(0, 0, 0), cur = d.state(0, 0, 0);
  d.se2->copyState(prev.get(), a);
  double walked = 0.0;
  for (int k = 1; k < steps; ++k) {  // t < 1: OMPL copies `to` at t = 1, which would hide a curve that misses it
    d.se2->interpolate(a, b, static_cast<double>(k) / steps, cur.get());
    const double ds = std::hypot(cur->getX() - prev->getX(), cur->getY() - prev->getY());
    const double dyaw = std::abs(std::remainder(cur->getYaw() - prev->getYaw(), 2.0 * M_PI));
    ASSERT_LE(dyaw, ds / rho * (1.0 + 1e-4) + 1e-9) << "step " << k;  // a chord is shorter than its arc
    walked += ds;
    d.se2->copyState(prev.get(), cur.get());
  }
  const auto* end = prev.get();
  const auto* goal = b->as<ob::SE2StateSpace::StateType>();
  walked += std::hypot(goal->getX() - end->getX(), goal->getY() - end->getY());
  EXPECT_LT(std::hypot(goal->getX() - end->getX(), goal->getY() - end->getY()), 1.1 * length / steps + 1e-4);
  EXPECT_LT(std::abs(std::remainder(goal->getYaw() - end->getYaw(), 2.0 * M_PI)), 1.1 * length / steps / rho + 1e-4);
  EXPECT_NEAR(walked, length, 1e-3 * length + 1e-4);  // a chord polygon of arcs: shorter by O(step^2 / rho)
}

TEST(DubinsSpace, NearlyStraightLongCurvesDoNotAbort) {
  // Straight for D, then a left arc of 1 rad, with the start heading 0.2-0.4 urad to the left: OMPL 1.5.2
  // snaps the first turn (2 pi - delta) to 0 and its 2e-6 assertion then aborts the process for D >= 30 m.
  const double rho = 1.5, q = 1.0;
  const DubinsSe2 d(rho);
  for (const double delta : {2e-7, 3e-7, 4e-7})
    for (const double D : {30.0, 300.0}) {
      SCOPED_TRACE(testing::Message() << "delta " << delta << ", D " << D);
      const auto a = d.state(0.0, 0.0, delta), b = d.state(D + rho * std::sin(q), rho * (1.0 - std::cos(q)), q);
      EXPECT_NEAR(d.se2->distance(a.get(), b.get()), D + rho * q, 1e-4 * D);
      expectDubinsCurve(d, a.get(), b.get(), rho);
    }
}

TEST(DubinsSpace, AgreesWithOmplsDubinsSpace) {
  // Where OMPL's own space does not abort, the curves are OMPL's: same length, same states along them.
  const double rho = 2.0;
  const DubinsSe2 d(rho);
  auto ompl_space = std::make_shared<ob::DubinsStateSpace>(rho, false);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-10.0, 10.0), yaw(-M_PI, M_PI);
  ob::ScopedState<ob::SE2StateSpace> mine(d.se2);
  ob::ScopedState<ob::DubinsStateSpace> theirs(ompl_space);
  for (int i = 0; i < 500; ++i) {
    const auto a = d.state(xy(rng), xy(rng), yaw(rng)), b = d.state(xy(rng), xy(rng), yaw(rng));
    ASSERT_NEAR(d.se2->distance(a.get(), b.get()), ompl_space->distance(a.get(), b.get()), 1e-9) << i;
    for (const double t : {0.25, 0.5, 0.9}) {
      d.se2->interpolate(a.get(), b.get(), t, mine.get());
      ompl_space->interpolate(a.get(), b.get(), t, theirs.get());
      ASSERT_NEAR(mine->getX(), theirs->getX(), 1e-9) << i;
      ASSERT_NEAR(mine->getY(), theirs->getY(), 1e-9) << i;
      ASSERT_NEAR(std::remainder(mine->getYaw() - theirs->getYaw(), 2 * M_PI), 0.0, 1e-9) << i;
    }
    if (i < 50) expectDubinsCurve(d, a.get(), b.get(), rho);
  }
}

TEST(PlanarSpace, EachMotionModelDrivesItsOwnCurves) {
  const double rho = 1.5;
  const auto state = [](const ob::StateSpacePtr& space, double x, double y, double yaw) {
    ob::ScopedState<ob::SE2StateSpace> s(space);
    s->setXY(x, y);
    s->setYaw(yaw);
    return s;
  };
  const ob::StateSpacePtr se2 = makePlanarSpace(MotionModel::SE2, 0.0);  // SE2 has no turning radius
  const ob::StateSpacePtr dubins = makePlanarSpace(MotionModel::Dubins, rho);
  const ob::StateSpacePtr rs = makePlanarSpace(MotionModel::ReedsShepp, rho);
  // 3 m straight back, same heading: SE2 slides, Reeds-Shepp reverses, a Dubins car must turn a full circle
  // (heading 0 -> pi -> 0) before it can get there.
  const auto origin = state(se2, 0, 0, 0), back = state(se2, -3, 0, 0);
  EXPECT_NEAR(se2->distance(origin.get(), back.get()), 3.0, 1e-9);
  EXPECT_NEAR(rs->distance(origin.get(), back.get()), 3.0, 1e-9);
  EXPECT_GE(dubins->distance(origin.get(), back.get()), 2.0 * M_PI * rho - 1e-9);
  // A half circle to the left: pi rho for both cars.
  const auto turned = state(se2, 0, 2 * rho, M_PI - 1e-12);
  EXPECT_NEAR(dubins->distance(origin.get(), turned.get()), M_PI * rho, 1e-6);
  EXPECT_NEAR(rs->distance(origin.get(), turned.get()), M_PI * rho, 1e-6);
  // The elevation space composes exactly this planar model.
  const DubinsSe2 composed(rho);
  EXPECT_EQ(typeid(*composed.se2), typeid(*dubins));
  EXPECT_NEAR(composed.se2->distance(origin.get(), turned.get()), M_PI * rho, 1e-6);
}

TEST(ElevationStateSpace, DistanceAccountsForZ) {
  Fixture f(deckMap());
  auto a = f.state(0.5, 0.5, 0.2), b = f.state(0.5, 0.5, 5.2), c = f.state(3.5, 4.5, 0.2);
  EXPECT_NEAR(f.si->distance(a.get(), b.get()), 5.0, 1e-9);
  EXPECT_NEAR(f.si->distance(a.get(), c.get()), 5.0, 1e-9);  // SE2 3-4-5, same heading, same z
}

/// The SE2 distance is computed directly (ElevationStateSpace::distance) and must be OMPL's compound distance bit
/// for bit, headings across the +-pi seam included: planners' results stay identical.
TEST_P(EveryModel, DistanceIsOmplsCompoundDistanceBitForBit) {
  RobotModel robot;
  robot.motion_model = GetParam();
  Fixture f(hillMap(), robot);
  const auto& space = f.planner.space();
  ob::StateSamplerPtr uniform = space->allocUniformStateSampler();
  ob::ScopedState<ElevationStateSpace> a(space), b(space);
  int seam = 0;
  for (int k = 0; k < 20000; ++k) {
    uniform->sampleUniform(a.get());
    uniform->sampleUniform(b.get());
    if (k % 4 == 0) b->setXYZYaw(b->getX(), b->getY(), b->getZ(), -a->getYaw());  // across the seam, often
    seam += std::abs(a->getYaw() - b->getYaw()) > M_PI;
    const double ours = space->distance(a.get(), b.get());
    const double ompl = space->ompl::base::CompoundStateSpace::distance(a.get(), b.get());
    ASSERT_EQ(ours, ompl) << "state pair " << k;
  }
  EXPECT_GT(seam, 1000) << "pairs whose headings are nearer across +-pi";
}

/// Interpolation's SE2 part and the bounds test are computed directly for the SE2 model and must be OMPL's bit
/// for bit: headings across the +-pi seam, states on, just inside and just outside every bound.
TEST_P(EveryModel, PlanarInterpolationAndBoundsAreOmplsBitForBit) {
  RobotModel robot;
  robot.motion_model = GetParam();
  Fixture f(hillMap(), robot);
  const auto& space = f.planner.space();
  const ob::StateSpacePtr& planar = space->getSubspace(0);
  const auto* se2 = planar->as<ob::SE2StateSpace>();
  const ob::RealVectorBounds& xy = se2->getBounds();
  const ob::RealVectorBounds& zb = space->getSubspace(1)->as<ob::RealVectorStateSpace>()->getBounds();
  ob::StateSamplerPtr uniform = space->allocUniformStateSampler();
  ob::ScopedState<ElevationStateSpace> a(space), b(space), ours(space), ompl(space);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double eps = std::numeric_limits<double>::epsilon();
  int outside = 0, seam = 0;
  for (int k = 0; k < 20000; ++k) {
    uniform->sampleUniform(a.get());
    uniform->sampleUniform(b.get());
    if (k % 4 == 0) b->setXYZYaw(b->getX(), b->getY(), b->getZ(), -a->getYaw());
    seam += std::abs(a->getYaw() - b->getYaw()) > M_PI;
    const double t = unit(rng);
    space->interpolatePlanar(a.get(), b.get(), t, ours.get());
    planar->interpolate(a->components[0], b->components[0], t, ompl->components[0]);
    const auto* o = ours->as<ob::SE2StateSpace::StateType>(0);
    const auto* e = ompl->as<ob::SE2StateSpace::StateType>(0);
    ASSERT_EQ(o->getX(), e->getX()) << k;
    ASSERT_EQ(o->getY(), e->getY()) << k;
    ASSERT_EQ(o->getYaw(), e->getYaw()) << k;
    // A coordinate put on a bound, a hair inside or outside it (within and beyond OMPL's epsilon), or the yaw on
    // +-pi.
    const double offsets[] = {0.0, eps, -eps, 4 * eps, -4 * eps, 1e-9, -1e-9, 0.5, -0.5};
    const double off = offsets[k % 9];
    auto* c = a->as<ob::SE2StateSpace::StateType>(0);
    switch (k % 7) {
      case 0: c->setX((k % 2 ? xy.low[0] : xy.high[0]) + off); break;
      case 1: c->setY((k % 2 ? xy.low[1] : xy.high[1]) + off); break;
      case 2: a->as<ob::RealVectorStateSpace::StateType>(1)->values[0] = (k % 2 ? zb.low[0] : zb.high[0]) + off; break;
      case 3: c->setYaw(k % 2 ? M_PI : -M_PI); break;
      case 4: c->setYaw((k % 2 ? M_PI : -M_PI) + off); break;
      default: break;
    }
    const bool in = space->satisfiesBounds(a.get());
    ASSERT_EQ(in, space->ob::CompoundStateSpace::satisfiesBounds(a.get())) << k;
    outside += !in;
  }
  EXPECT_GT(seam, 1000);
  EXPECT_GT(outside, 3000);
}

TEST(SurfelSampling, DrawsTraversableSurfelsWithRandomHeadings) {
  Fixture f(deckMap());
  auto sampler = f.planner.space()->allocStateSampler();
  auto s = f.state(0, 0, 0);
  double sx = 0, sxx = 0;
  int valid = 0, deck = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    sampler->sampleUniform(s.get());
    valid += f.si->isValid(s.get());
    deck += s->getZ() > 4.0;
    sx += s->getYaw();
    sxx += s->getYaw() * s->getYaw();
  }
  EXPECT_EQ(valid, n);
  const double mean = sx / n, var = sxx / n - mean * mean;
  EXPECT_NEAR(var, M_PI * M_PI / 3.0, 0.3);  // uniform on [-pi, pi)
  // The deck holds 48 of ~624 m^2 of surface: about 7 % of the samples.
  EXPECT_NEAR(static_cast<double>(deck) / n, 48.0 / (576.0 + 48.0), 0.025);
  // OMPL's uniform sampling (the comparison switch) lands mostly off the thin surface volume.
  f.planner.space()->setStateSamplerAllocator(uniformStateSamplerAllocator());
  auto uniform = f.planner.space()->allocStateSampler();
  int uniform_valid = 0;
  for (int k = 0; k < 1000; ++k) {
    uniform->sampleUniform(s.get());
    uniform_valid += f.si->isValid(s.get());
  }
  EXPECT_LT(uniform_valid, 300);
}

TEST(SurfelSampling, ValidStateSamplerAndSampleNear) {
  Fixture f(deckMap());
  auto vss = f.si->allocValidStateSampler();
  EXPECT_EQ(vss->getName(), "surfel");
  auto s = f.state(0, 0, 0), near = f.state(0.0, 0.0, 5.2);
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(vss->sample(s.get()));
    EXPECT_TRUE(f.si->isValid(s.get()));
    ASSERT_TRUE(vss->sampleNear(s.get(), near.get(), 1.0));
    EXPECT_TRUE(f.si->isValid(s.get()));
    EXPECT_LE(std::hypot(s->getX(), s->getY()), 1.0 + 1e-9);
    EXPECT_NEAR(s->getZ(), 5.2, 0.05);  // near a deck state: stays on the deck, never the road below
  }
}

TEST(SurfelSampling, CostWeightingPrefersLowCost) {
  // Smooth ground for x < 0, rough but traversable ground for x >= 0.
  test::Noise noise(5);
  auto pts = test::heightField(-8, 8, -4, 4, 0.05, [](double, double) { return 0.0; });
  for (auto& p : pts)
    if (p.x() >= 0) p.z() += noise(0.04);
  PlannerOptions uniform, weighted;
  weighted.cost_weighted_sampling = true;
  const auto map = std::make_shared<const SurfelMap>(SurfelMap::build(pts));
  const auto mean_cost = [&](const PlannerOptions& o) {
    Fixture f(map, {}, o);
    auto sampler = f.planner.space()->allocStateSampler();
    auto s = f.state(0, 0, 0);
    double c = 0;
    for (int k = 0; k < 3000; ++k) {
      sampler->sampleUniform(s.get());
      c += f.planner.traversability().costAt(s->position());
    }
    return c / 3000;
  };
  EXPECT_LT(mean_cost(weighted), 0.6 * mean_cost(uniform));
}

TEST(SurfelSampling, CanBeRestrictedToTheStartRegion) {
  // A plateau 2 m up with vertical walls: no motion connects it to the ground.
  auto pts = test::heightField(-8, 8, -8, 8, 0.1,
                               [](double x, double y) { return (std::abs(x - 4) < 2 && std::abs(y) < 2) ? 2.0 : 0.0; });
  const auto map = std::make_shared<const SurfelMap>(SurfelMap::build(pts));
  Fixture f(map);
  const auto& regions = f.planner.traversability().regions();
  const auto ground = map->surfaceNear({-5, 0, 0.2}, 0.5), plateau = map->surfaceNear({4, 0, 2.2}, 0.5);
  ASSERT_TRUE(ground && plateau);
  EXPECT_NE(regions[ground.surfel], regions[plateau.surfel]);
  f.planner.space()->setStateSamplerAllocator(surfelStateSamplerAllocator(
      std::make_shared<const SurfelDistribution>(f.planner.traversability(), false, regions[ground.surfel])));
  auto sampler = f.planner.space()->allocStateSampler();
  auto s = f.state(0, 0, 0);
  for (int k = 0; k < 2000; ++k) {
    sampler->sampleUniform(s.get());
    ASSERT_LT(s->getZ(), 1.0);
  }
}

TEST(SurfelSampling, AGuidedCopySharesItsMembersAndDrawsAlike) {
  // withGuide() copies a distribution for every problem: the members and weights are shared, not copied (a
  // region of a large map holds millions of surfels), and an unguided copy draws exactly as the original.
  Fixture f(hillMap());
  for (const bool weighted : {false, true}) {
    const auto dist = std::make_shared<const SurfelDistribution>(f.planner.traversability(), weighted, -1);
    const auto copy = dist->withGuide(nullptr, 0.5);
    EXPECT_EQ(&copy->members(), &dist->members());
    EXPECT_EQ(copy->guide(), nullptr);
    for (int k = 0; k < 1000; ++k) {
      const double u = (k + 0.5) / 1000.0;
      ASSERT_EQ(copy->draw(u), dist->draw(u)) << u;
    }
  }
}

TEST(Validity, ExplainsWhyAStateIsInvalid) {
  auto pts = test::heightField(-6, 6, -6, 6, 0.05,
                               [](double x, double) { return x > 2 ? std::tan(test::rad(30)) * (x - 2) : 0.0; });
  // A low slab 0.7 m above the ground over x in [-4, -2]: a ceiling for a 1 m tall robot.
  const auto slab = test::heightField(-4, -2, -1, 1, 0.05, [](double, double) { return 0.7; });
  pts.insert(pts.end(), slab.begin(), slab.end());
  const auto map = std::make_shared<const SurfelMap>(SurfelMap::build(pts));
  RobotModel tall;
  tall.check_body = true;
  tall.height_m = 1.0;
  Fixture f(map, tall);
  const auto* checker = static_cast<const SurfelValidityChecker*>(f.si->getStateValidityChecker().get());
  EXPECT_TRUE(checker->explain(f.state(0.0, 0.0, 0.2).get()));
  EXPECT_EQ(checker->explain(f.state(0.0, 0.0, 1.5).get()).reason, InvalidReason::OffSurface);
  const Validity steep = checker->explain(f.state(4.5, 0.0, std::tan(test::rad(30)) * 2.5 + 0.23).get());
  EXPECT_EQ(steep.reason, InvalidReason::NonTraversable);
  EXPECT_TRUE(steep.failed_critics & kTiltFailed) << steep.describe();
  EXPECT_NE(steep.describe().find("tilt"), std::string::npos);
  // Under the slab the ground itself is a ceiling's floor for the tall robot: no headroom.
  const Validity under = checker->explain(f.state(-3.0, 0.0, 0.2).get());
  EXPECT_EQ(under.reason, InvalidReason::NonTraversable);
  EXPECT_EQ(under.failed_critics, kNoHeadroom) << under.describe();
  EXPECT_NE(under.describe().find("no headroom"), std::string::npos);
  // Beside the slab the ground has headroom, but the 1 m long body reaches 0.2 m under the slab's edge.
  EXPECT_EQ(checker->explain(f.state(-1.7, 0.0, 0.2).get()).reason, InvalidReason::BodyCollision);
  EXPECT_EQ(checker->explain(f.state(50.0, 0.0, 0.2).get()).reason, InvalidReason::OutOfBounds);
  // A short robot passes under the slab.
  RobotModel short_robot = tall;
  short_robot.height_m = 0.5;
  Fixture g(map, short_robot);
  EXPECT_TRUE(g.si->isValid(g.state(-3.0, 0.0, 0.2).get()));
}

TEST(MotionValidator, RefusesLayerJumpsAndHighSteps) {
  Fixture f(deckMap());
  const auto* mv = static_cast<const SurfelMotionValidator*>(f.si->getMotionValidator().get());
  // Along the road under the deck, and along the deck: fine. From the deck down to the road: refused.
  EXPECT_TRUE(f.si->checkMotion(f.state(-8, 0, 0.2).get(), f.state(8, 0, 0.2).get()));
  EXPECT_TRUE(f.si->checkMotion(f.state(-5, 0, 5.2).get(), f.state(5, 1, 5.2).get()));
  EXPECT_FALSE(f.si->checkMotion(f.state(0, 0, 5.2).get(), f.state(0, 8, 0.2).get()));
  EXPECT_FALSE(f.si->checkMotion(f.state(0, 0, 5.2).get(), f.state(0, 0, 0.2).get()));
  // Resolution is in metres: a 4 m straight motion is checked every 5 cm.
  EXPECT_EQ(mv->steps(f.state(-8, 0, 0.2).get(), f.state(-4, 0, 0.2).get()), 80u);

  // A 10 cm step: within every critic, but above a robot whose max step is 5 cm.
  const auto step = std::make_shared<const SurfelMap>(
      SurfelMap::build(test::heightField(-5, 5, -3, 3, 0.05, [](double x, double) { return x > 0 ? 0.1 : 0.0; })));
  RobotModel careful;
  careful.max_step_m = 0.05;
  Fixture g(step, careful), h(step);
  for (Fixture* fx : {&g, &h}) {
    ASSERT_TRUE(fx->si->isValid(fx->state(-3, 0, 0.2).get()));
    ASSERT_TRUE(fx->si->isValid(fx->state(3, 0, 0.3).get()));
  }
  EXPECT_FALSE(g.si->checkMotion(g.state(-3, 0, 0.2).get(), g.state(3, 0, 0.3).get()));
  EXPECT_TRUE(h.si->checkMotion(h.state(-3, 0, 0.2).get(), h.state(3, 0, 0.3).get()));
  std::pair<ob::State*, double> last{g.si->allocState(), 0.0};
  EXPECT_FALSE(mv->checkMotion(f.state(0, 0, 5.2).get(), f.state(0, 8, 0.2).get(), last));
  EXPECT_GT(last.second, 0.1);
  EXPECT_LT(last.second, 0.5);  // the deck ends at y = 2 of 8
  g.si->freeState(last.first);
}

/// The same checks through OMPL's generic path: a checker of another type, so SurfelMotionValidator
/// interpolates and calls isValid() state by state instead of its one walk per state.
class PlainChecker : public SurfelValidityChecker {
public:
  using SurfelValidityChecker::SurfelValidityChecker;
};

TEST_P(EveryModel, MotionChecksFromOneWalkPerStateEqualInterpolateThenIsValid) {
  // Scanned road under a deck, and a voxelised car park with its ramps (10-15 %) and slabs: every motion
  // between random states (valid or not, 0.2-8 m) has the same outcome and the same last valid state and
  // place as through interpolate() and isValid(), with and without the body check.
  const auto car_park =
      std::make_shared<const SurfelMap>(SurfelMap::build(voxelDownsample(makeScene("car_park").points, 0.2)));
  for (const auto& map : {deckMap(), car_park})
    for (const bool body : {false, true}) {
      RobotModel robot;
      robot.motion_model = GetParam();
      robot.check_body = body;
      Fixture f(map, robot);
      const auto& space = f.planner.space();
      const ob::MotionValidator& mv = *f.si->getMotionValidator();
      const ob::StateValidityCheckerPtr own = f.si->getStateValidityChecker();
      ASSERT_EQ(typeid(*own), typeid(SurfelValidityChecker));
      const auto plain = std::make_shared<PlainChecker>(f.si);
      ob::StateSamplerPtr surfel = space->allocDefaultStateSampler();
      ob::StateSamplerPtr uniform = space->CompoundStateSpace::allocDefaultStateSampler();
      ob::State *a = f.si->allocState(), *b = f.si->allocState(), *la = f.si->allocState(), *lb = f.si->allocState();
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> len(0.2, 8.0);
      int valid = 0, invalid = 0;
      for (int k = 0; k < 300; ++k) {
        surfel->sampleUniform(a);
        if (k % 3 == 0)
          uniform->sampleUniform(b);
        else
          surfel->sampleUniformNear(b, a, len(rng));
        std::pair<ob::State*, double> last_own{la, -1.0}, last_plain{lb, -1.0};
        f.si->setStateValidityChecker(own);
        const bool by_walk = mv.checkMotion(a, b, last_own);
        f.si->setStateValidityChecker(plain);
        const bool by_ompl = mv.checkMotion(a, b, last_plain);
        ASSERT_EQ(by_walk, by_ompl) << k;
        (by_walk ? valid : invalid)++;
        if (!by_walk) {
          EXPECT_EQ(last_own.second, last_plain.second) << k;
          EXPECT_TRUE(space->equalStates(la, lb)) << k;
          EXPECT_EQ(space->distance(la, lb), 0.0) << k;
        }
      }
      // Both outcomes are exercised, so the comparison means something.
      EXPECT_GT(valid, 30);
      EXPECT_GT(invalid, 30);
      for (ob::State* s : {a, b, la, lb}) f.si->freeState(s);
    }
}

TEST(CostObjective, IntegratesSurfelCostAlongTheMotion) {
  auto pts =
      test::heightField(-6, 6, -3, 3, 0.05, [](double x, double) { return x > 0 ? std::tan(test::rad(10)) * x : 0.0; });
  const auto map = std::make_shared<const SurfelMap>(SurfelMap::build(pts));
  Fixture f(map);
  const auto obj = makeObjective(f.si, ObjectiveKind::Cost);
  auto a = f.state(-5, 0, 0.2), b = f.state(-1, 0, 0.2);
  // Flat ground: cost ~0. On the 10 deg slope: J = M * 0.25 * (10/20) + hd share, for ~4 m.
  EXPECT_LT(obj->motionCost(a.get(), b.get()).value(), 4.0 * 2.0);
  const double zc = std::tan(test::rad(10)) * 3.0 + 0.2 / std::cos(test::rad(10));
  auto c = f.state(1.5, 0, std::tan(test::rad(10)) * 1.5 + 0.2 / std::cos(test::rad(10))),
       d = f.state(4.5, 0, zc + std::tan(test::rad(10)) * 1.5);
  const double j = f.planner.traversability().costAt(c->position());
  EXPECT_GT(j, 255.0 * 0.25 * 0.5 - 5.0);
  const double arc = 3.0 / std::cos(test::rad(10));
  EXPECT_NEAR(obj->motionCost(c.get(), d.get()).value(), j * arc, 0.1 * j * arc);
  EXPECT_NEAR(obj->stateCost(c.get()).value(), j, 1e-9);
  // Combined = length + w * SCOO.
  const auto comb = makeObjective(f.si, ObjectiveKind::Combined, 0.01);
  EXPECT_NEAR(comb->motionCost(c.get(), d.get()).value(),
              f.si->distance(c.get(), d.get()) + 0.01 * obj->motionCost(c.get(), d.get()).value(), 1e-6);
}

}  // namespace
}  // namespace surfel_nav
