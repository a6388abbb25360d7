// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// The thread-safety guarantees of the README, exercised so that ThreadSanitizer can see them (the TSan stage
// of scripts/test runs this file with the other threaded tests): const queries of one SurfelMap from many
// threads at once; Traversability::regions() and the space's surfel distribution computed lazily by racing
// first callers; validity, motion and cost checks shared by threads (as PRM* and AnytimePathShortening
// share them); one SurfelPlanner per thread on one map; OpenMP map builds started from several threads.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/Console.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "surfel_nav/surfel_nav.hpp"
#include "test_util.hpp"

namespace surfel_nav {
namespace {

constexpr int kThreads = 4;

std::vector<Eigen::Vector3d> terrain() {
  // Hills with a deck above part of them: two layers, so the layer queries have work to do.
  auto pts = test::heightField(
      -6, 6, -6, 6, 0.1, [](double x, double y) { return 0.5 * std::sin(x / 2) * std::cos(y / 3); }, 0.01, 21);
  const auto deck = test::heightField(
      -2, 2, -1, 1, 0.1, [](double, double) { return 2.5; }, 0.005, 22);
  pts.insert(pts.end(), deck.begin(), deck.end());
  return pts;
}

const std::shared_ptr<const SurfelMap>& sharedMap() {
  static const auto map = std::make_shared<const SurfelMap>(SurfelMap::build(terrain()));
  return map;
}

/// Runs body(t) on kThreads threads released together.
template <class F>
void together(F&& body) {
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      ready.fetch_add(1);
      while (ready.load() < kThreads) std::this_thread::yield();
      body(t);
    });
  for (auto& th : threads) th.join();
}

/// A digest of many queries at points of the map, the same from any thread.
double queryDigest(const SurfelMap& map) {
  double sum = 0.0;
  for (double x = -5.5; x <= 5.5; x += 0.37)
    for (double y = -5.5; y <= 5.5; y += 0.41) {
      for (const double z : {0.2, 2.7}) {
        const Eigen::Vector3d p(x, y, z);
        const SurfacePoint s = map.surfaceNear(p, 1.0);
        if (s) sum += s.position.z() + s.surfel;
        const SurfacePoint n = map.snap(p, 0.5, [&](std::uint32_t i) { return map.surfel(i).traversable(); });
        if (n) sum += 0.5 * n.position.z();
        const SurfacePoint c = map.occupant(p);
        if (c) sum += map.surfel(c.surfel).cost * 1e-3 + map.surfel(c.surfel).traversable();
        const SurfacePoint o = map.occupant(p, VolumeModel::Waffle);
        if (o) sum += o.offset_m;
        Eigen::Vector3d on;
        const SurfacePoint f = map.occupantOnSurface(p, on);
        sum += 1e-2 * on.z() + (f ? 1e-3 * f.surfel : 0.0);
        for (std::uint32_t i : map.nearestSurfels(p, 3, 0.5)) sum += 1e-6 * i;
      }
      for (const auto& l : map.layersAt(x, y)) sum += l.position.z();
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d(x, y, 1.0);
      sum += map.anyPointInBox(pose, {0.3, 0.3, 0.5});
    }
  return sum;
}

TEST(ThreadSafety, ConstMapQueriesFromManyThreads) {
  const SurfelMap& map = *sharedMap();
  const double reference = queryDigest(map);
  std::vector<double> got(kThreads, 0.0);
  const SurfelMap copy = map;  // copies share the immutable data
  together([&](int t) { got[t] = queryDigest(t % 2 ? copy : map); });
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(got[t], reference) << t;
}

TEST(ThreadSafety, LazyRegionsAndDistributionsRaceSafely) {
  const auto trav = std::make_shared<const Traversability>(sharedMap(), RobotModel{});
  const auto space = std::make_shared<ElevationStateSpace>(trav);
  std::vector<std::size_t> regions(kThreads), dist(kThreads);
  together([&](int t) {
    regions[t] = trav->regions().size() + static_cast<std::size_t>(trav->regions()[trav->traversableIndices()[0]]);
    dist[t] = space->surfelDistribution()->size();
    auto sampler = space->allocDefaultStateSampler();  // per-thread samplers over the shared distribution
    ompl::base::ScopedState<ElevationStateSpace> s(space);
    for (int k = 0; k < 200; ++k) sampler->sampleUniform(s.get());
  });
  for (int t = 1; t < kThreads; ++t) {
    EXPECT_EQ(regions[t], regions[0]);
    EXPECT_EQ(dist[t], dist[0]);
  }
}

TEST(ThreadSafety, CheckersAndObjectiveSharedByThreads) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  SurfelPlanner planner(sharedMap(), RobotModel{});
  const ompl::base::SpaceInformationPtr& si = planner.simpleSetup()->getSpaceInformation();
  si->setup();  // (SimpleSetup::setup() needs a goal first: OMPL picks its default planner from it)
  const auto objective = makeObjective(si, ObjectiveKind::Combined, 4.0 / 255.0);
  std::vector<double> digest(kThreads, 0.0);
  together([&](int t) {
    auto sampler = si->allocValidStateSampler();
    ompl::base::State* a = si->allocState();
    ompl::base::State* b = si->allocState();
    double sum = 0.0;
    for (int k = 0; k < 150; ++k) {
      if (!sampler->sample(a) || !sampler->sampleNear(b, a, 1.0)) continue;
      sum += si->isValid(a) + si->checkMotion(a, b);
      std::pair<ompl::base::State*, double> last(b, 0.0);
      si->getMotionValidator()->checkMotion(a, b, last);
      const double cost = objective->motionCost(a, b).value();  // concurrently; samples differ per thread
      if (!std::isfinite(cost)) sum = -1e9;
    }
    si->freeState(a);
    si->freeState(b);
    digest[t] = sum;
  });
  for (double d : digest) EXPECT_GE(d, 0.0);
}

TEST(ThreadSafety, OnePlannerPerThreadOnOneMap) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  std::vector<int> exact(kThreads, 0);
  together([&](int t) {
    PlannerOptions opt;
    opt.planner = t % 2 ? "RRTConnect" : "RRTstar";
    opt.time_s = 3.0;
    SurfelPlanner planner(sharedMap(), RobotModel{}, opt);
    const PlanResult r = planner.plan({-5, -5, 0.3, 0}, {5, 4, 0.3, 1});
    exact[t] = r.exact;
  });
  for (int t = 0; t < kThreads; ++t) EXPECT_TRUE(exact[t]) << t;
}

TEST(ThreadSafety, OpenMpBuildsStartedFromSeveralThreads) {
  const auto pts = terrain();
  SurfelMapParams one;
  one.num_threads = 1;
  const SurfelMap reference = SurfelMap::build(pts, one);
  std::vector<std::unique_ptr<SurfelMap>> maps(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      SurfelMapParams p;
      p.num_threads = 2;
      maps[t] = std::make_unique<SurfelMap>(SurfelMap::build(pts, p));
    });
  for (auto& th : threads) th.join();
  for (const auto& m : maps) {
    ASSERT_EQ(m->size(), reference.size());
    for (std::size_t i = 0; i < reference.size(); ++i) {
      ASSERT_EQ(m->surfel(i).center, reference.surfel(i).center) << i;
      ASSERT_EQ(std::memcmp(&m->surfel(i).tilt_deg, &reference.surfel(i).tilt_deg, 5 * sizeof(float)), 0) << i;
    }
  }
}

}  // namespace
}  // namespace surfel_nav
