// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers

// bench_micro: Google Benchmark micro-benchmarks of the planning primitives on a 1 M-point terrain map
// (benchmarks/terrain.hpp, d_s 0.2 m, r_s 0.6 m): state validity check, motion check (per metre), surfel
// sampling and the nearest-surface query, and in the same run the published approach's queries
// (micro_reference.hpp): the robot box against an OctoMap of the same cloud with FCL
// (ValidityCheck/reference_fcl_octomap) and PCL's KdTreeFLANN::radiusSearch over the surfels
// (SurfelMap/reference_kdtree_radius). Targets (issue 13): validity <= 300 ns, uniform-state validity <= 150 ns,
// surfaceNear <= 250 ns, motion check <= 3 us per metre, validity >= 50x the FCL/OctoMap reference. Our own
// options are translated into Google Benchmark's; any --benchmark_* option passes through. --json FILE writes
// Google Benchmark's JSON plus the medians, the ratios to the references and the targets' verdicts.

#include <benchmark/benchmark.h>
#include <ompl/base/ScopedState.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "micro_reference.hpp"
#include "surfel_nav/ompl/surfel_samplers.hpp"
#include "surfel_nav/ompl/surfel_validity.hpp"
#include "terrain.hpp"

namespace ob = ompl::base;
using namespace surfel_nav;
using namespace surfel_nav::bench;

namespace {

constexpr std::size_t kStates = 4096;

/// The map, a planner on it and pre-drawn query data, built once.
struct Fixture {
  std::shared_ptr<const SurfelMap> map;
  std::unique_ptr<SurfelPlanner> planner;
  std::unique_ptr<SurfelPlanner> body_planner;  // RobotModel::check_body: the box the reference tests
  std::unique_ptr<OctomapBoxChecker> octomap;   // null without FCL and OctoMap
  std::unique_ptr<KdTreeSurfaceQuery> kdtree;
  struct BoxPose {
    Eigen::Vector3d ground, normal;
    double yaw;
  };
  std::vector<BoxPose> box_poses;  // per valid state: the ground under it and its normal, given to the reference
  double kdtree_agreement = 0.0;   // fraction of surface_queries where the reference picks surfaceNear's surfel
  /// FNV-1a over every answer of the query sets (validity of each state, with and without the body check; each
  /// motion's validity; surfaceNear's surfel and height): equal digests, identical results (issue 13: a faster
  /// layout must not change an answer).
  std::string results_digest;
  std::vector<ob::State*> valid_states;                    // on traversable surfels (sampled)
  std::vector<ob::State*> random_states;                   // uniform in the space's bounds (mostly invalid)
  std::vector<std::pair<ob::State*, ob::State*>> motions;  // valid states 1-5 m apart
  double motion_metres = 0.0;                              // total SE2 length of `motions`
  std::vector<Eigen::Vector3d> surface_queries;            // x, y on the map, z within +-0.3 m of the elevated layer
  double build_s = 0.0;
};

Fixture* g_fixture = nullptr;

std::string digestOfResults(const Fixture& f) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&](const void* data, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) h = (h ^ static_cast<const unsigned char*>(data)[k]) * 1099511628211ull;
  };
  const ob::SpaceInformationPtr& si = f.planner->simpleSetup()->getSpaceInformation();
  const ob::SpaceInformationPtr& body = f.body_planner->simpleSetup()->getSpaceInformation();
  for (const auto* states : {&f.valid_states, &f.random_states})
    for (const ob::State* s : *states) {
      const std::uint8_t v[2] = {static_cast<std::uint8_t>(si->isValid(s)),
                                 static_cast<std::uint8_t>(body->isValid(s))};
      mix(v, 2);
    }
  for (const auto& m : f.motions) {
    const std::uint8_t v = si->checkMotion(m.first, m.second);
    mix(&v, 1);
  }
  for (const Eigen::Vector3d& q : f.surface_queries) {
    const SurfacePoint sp = f.map->surfaceNear(q, 0.5);
    mix(&sp.surfel, sizeof sp.surfel);
    const double z = sp ? sp.position.z() : 0.0;
    mix(&z, sizeof z);
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

Fixture& fixture() { return *g_fixture; }

void makeFixture(std::size_t points, std::uint64_t seed, double octomap_resolution_m) {
  auto* f = new Fixture;
  const std::vector<Eigen::Vector3d> cloud = makeTerrain(points, seed);
  SurfelMapParams p;
  p.sampling_voxel_m = 0.2;
  p.neighbor_radius_m = 0.6;
  const auto t0 = std::chrono::steady_clock::now();
  f->map = std::make_shared<const SurfelMap>(SurfelMap::build(cloud, p));
  f->build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  f->planner = std::make_unique<SurfelPlanner>(f->map, RobotModel{}, PlannerOptions{});
  RobotModel body;
  body.check_body = true;
  f->body_planner = std::make_unique<SurfelPlanner>(f->map, body, PlannerOptions{});
  f->body_planner->simpleSetup()->getSpaceInformation()->setup();
  if (haveOctomapReference()) f->octomap = std::make_unique<OctomapBoxChecker>(cloud, octomap_resolution_m, body);
  f->kdtree = std::make_unique<KdTreeSurfaceQuery>(f->map);
  const ob::SpaceInformationPtr& si = f->planner->simpleSetup()->getSpaceInformation();
  si->setup();
  const auto& space = f->planner->space();
  ob::StateSamplerPtr surfel = space->allocDefaultStateSampler();
  ob::StateSamplerPtr uniform = space->CompoundStateSpace::allocDefaultStateSampler();
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < kStates; ++i) {
    ob::State* s = si->allocState();
    surfel->sampleUniform(s);
    f->valid_states.push_back(s);
    ob::State* u = si->allocState();
    uniform->sampleUniform(u);
    f->random_states.push_back(u);
  }
  std::uniform_real_distribution<double> len(1.0, 5.0), ang(-M_PI, M_PI);
  for (std::size_t i = 0; i < 512; ++i) {
    ob::State* a = f->valid_states[i];
    ob::State* b = si->allocState();
    surfel->sampleUniformNear(b, a, len(rng));
    f->motions.emplace_back(a, b);
    f->motion_metres += space->se2Distance(a, b);
  }
  std::uniform_real_distribution<double> dz(-0.3, 0.3);
  for (std::size_t i = 0; i < kStates; ++i) {
    const auto* e = f->valid_states[i]->as<ElevationStateSpace::StateType>();
    f->surface_queries.emplace_back(e->getX() + 0.05 * dz(rng), e->getY() + 0.05 * dz(rng), e->getZ() + dz(rng));
  }
  // The reference is given the ground and its normal under each state (not timed): it only tests the box.
  const double elevation = f->map->params().elevation_m;
  for (ob::State* st : f->valid_states) {
    const auto* e = st->as<ElevationStateSpace::StateType>();
    const SurfacePoint o = f->map->occupant(e->position());
    const Eigen::Vector3d n =
        o ? Eigen::Vector3d(f->map->surfel(o.surfel).normal.cast<double>()) : Eigen::Vector3d(Eigen::Vector3d::UnitZ());
    f->box_poses.push_back({e->position() - elevation * n, n, e->getYaw()});
  }
  std::size_t agree = 0;
  for (const Eigen::Vector3d& q : f->surface_queries)
    agree += f->kdtree->near(q, 0.5) == f->map->surfaceNear(q, 0.5).surfel;
  f->kdtree_agreement = static_cast<double>(agree) / static_cast<double>(f->surface_queries.size());
  g_fixture = f;
  f->results_digest = digestOfResults(*f);
}

/// Times `query(i)` over the query data, cyclically, and reports the fraction of true answers as `counter`.
template <class Query>
void timeCounted(benchmark::State& state, const char* counter, Query&& query) {
  std::size_t i = 0, yes = 0;
  for (auto _ : state) {
    yes += query(i);
    i = (i + 1) % kStates;
  }
  benchmark::DoNotOptimize(yes);
  state.counters[counter] = static_cast<double>(yes) / static_cast<double>(state.iterations());
}

template <class Valid>
void timeValidity(benchmark::State& state, Valid&& valid) {
  timeCounted(state, "valid_fraction", std::forward<Valid>(valid));
}

/// Times `distance(a, b)` over pairs of the query states, cyclically.
template <class Distance>
void timeDistance(benchmark::State& state, Distance&& distance) {
  const Fixture& f = fixture();
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += distance(f.valid_states[i], f.random_states[i]);
    i = (i + 1) % kStates;
  }
  benchmark::DoNotOptimize(sum);
}

const ob::StateValidityChecker& checkerOf(const SurfelPlanner& planner) {
  return *planner.simpleSetup()->getSpaceInformation()->getStateValidityChecker();
}

void BM_ValidityCheck_Valid(benchmark::State& state) {
  Fixture& f = fixture();
  const ob::StateValidityChecker& checker = checkerOf(*f.planner);
  timeValidity(state, [&](std::size_t i) { return checker.isValid(f.valid_states[i]); });
}

/// The same states with the body box checked against the cloud's points (RobotModel::check_body): the work the
/// FCL/OctoMap reference does.
void BM_ValidityCheck_ValidBody(benchmark::State& state) {
  Fixture& f = fixture();
  const ob::StateValidityChecker& checker = checkerOf(*f.body_planner);
  timeValidity(state, [&](std::size_t i) { return checker.isValid(f.valid_states[i]); });
}

/// The published approach: the robot box (footprint x [clearance, height] over the ground under the state,
/// turned to its heading) against an OctoMap of the cloud with fcl::collide.
void BM_ValidityCheck_ReferenceFclOctomap(benchmark::State& state) {
  Fixture& f = fixture();
  timeValidity(state, [&](std::size_t i) {
    const Fixture::BoxPose& b = f.box_poses[i];
    return f.octomap->free(b.ground, b.normal, b.yaw);
  });
}

void BM_ValidityCheck_UniformState(benchmark::State& state) {
  Fixture& f = fixture();
  const ob::StateValidityChecker& checker = checkerOf(*f.planner);
  timeValidity(state, [&](std::size_t i) { return checker.isValid(f.random_states[i]); });
}

void BM_MotionCheck(benchmark::State& state) {
  Fixture& f = fixture();
  const ob::MotionValidator& mv = *f.planner->simpleSetup()->getSpaceInformation()->getMotionValidator();
  std::size_t i = 0, ok = 0;
  double metres = 0.0;
  const double mean_len = f.motion_metres / static_cast<double>(f.motions.size());
  for (auto _ : state) {
    ok += mv.checkMotion(f.motions[i].first, f.motions[i].second);
    i = (i + 1) % f.motions.size();
  }
  metres = mean_len * static_cast<double>(state.iterations());
  benchmark::DoNotOptimize(ok);
  // Time per metre of motion: seconds / metre (kIsRate | kInvert turns metres/s into s/metre).
  state.counters["per_metre"] = benchmark::Counter(metres, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["mean_motion_m"] = mean_len;
  state.counters["valid_fraction"] = static_cast<double>(ok) / static_cast<double>(state.iterations());
}

/// The planners' nearest-neighbour searches call the space's distance most of all.
void BM_Distance(benchmark::State& state) {
  const auto& space = fixture().planner->space();
  timeDistance(state, [&](const ob::State* a, const ob::State* b) { return space->distance(a, b); });
}

/// The same through OMPL's CompoundStateSpace::distance (what ElevationStateSpace inherited before).
void BM_DistanceReferenceCompound(benchmark::State& state) {
  const auto& space = fixture().planner->space();
  timeDistance(state,
               [&](const ob::State* a, const ob::State* b) { return space->ob::CompoundStateSpace::distance(a, b); });
}

void BM_SurfelSample(benchmark::State& state) {
  Fixture& f = fixture();
  const auto& space = f.planner->space();
  ob::StateSamplerPtr sampler = space->allocDefaultStateSampler();  // SurfelStateSampler
  ob::State* s = space->allocState();
  for (auto _ : state) {
    sampler->sampleUniform(s);
    benchmark::ClobberMemory();
  }
  space->freeState(s);
}

void BM_SurfaceNear(benchmark::State& state) {
  Fixture& f = fixture();
  timeCounted(state, "hit_fraction",
              [&](std::size_t i) { return static_cast<bool>(f.map->surfaceNear(f.surface_queries[i], 0.5)); });
}

/// The published approach's surface query: PCL's KdTreeFLANN::radiusSearch over the elevated surfel centres,
/// then surfaceNear()'s rule on the candidates (micro_reference.hpp).
void BM_SurfaceNearReferenceKdTree(benchmark::State& state) {
  Fixture& f = fixture();
  timeCounted(state, "hit_fraction",
              [&](std::size_t i) { return f.kdtree->near(f.surface_queries[i], 0.5) != SurfacePoint::kNone; });
}

}  // namespace

int main(int argc, char** argv) {
  std::string json_path;
  std::size_t points = 1000000;
  std::uint64_t seed = 20260101;
  int repetitions = 5;
  double min_time = 0.2;
  double octomap_resolution = 0.2;  // d_s of the surfel map
  CLI::App app{
      "Google Benchmark micro-benchmarks on a synthetic terrain map (default 1 M points, d_s 0.2 m, r_s 0.6 m): "
      "validity check, motion check per metre, surfel sampling, nearest-surface query. Targets: validity < 1 us "
      "median, sample < 0.5 us. Options --benchmark_* are passed to Google Benchmark."};
  app.add_option("--json", json_path, "Write Google Benchmark's JSON plus medians and target verdicts here");
  app.add_option("--points", points, "Cloud size")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the terrain and of the query data")->capture_default_str();
  app.add_option("--repetitions", repetitions, "Repetitions of each benchmark (the median is reported)")
      ->capture_default_str();
  app.add_option("--min-time", min_time, "Minimum time per repetition [s]")->capture_default_str();
  app.add_option("--octomap-resolution", octomap_resolution,
                 "Leaf size of the reference OctoMap [m] (the cloud's points are its occupied leaves)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.allow_extras();
  CLI11_PARSE(app, argc, argv);

  // Google Benchmark's own arguments: ours translated, --benchmark_* passed through. The repetitions of all
  // benchmarks run in random interleaved order, so that a ratio of two medians (surfel_nav's and a reference's)
  // compares times taken across the same stretch of a shared machine's load, not one after the other.
  std::vector<std::string> gargs = {argv[0], "--benchmark_repetitions=" + std::to_string(repetitions),
                                    "--benchmark_min_time=" + std::to_string(min_time),
                                    "--benchmark_report_aggregates_only=true",
                                    "--benchmark_enable_random_interleaving=true"};
  const std::string gbench_json = json_path.empty() ? std::string() : json_path + ".gbench.json";
  if (!gbench_json.empty()) {
    gargs.push_back("--benchmark_out=" + gbench_json);
    gargs.push_back("--benchmark_out_format=json");
  }
  for (const std::string& extra : app.remaining()) {
    if (extra.rfind("--benchmark_", 0) != 0) {
      std::fprintf(stderr, "bench_micro: unknown option %s\n", extra.c_str());
      return 2;
    }
    gargs.push_back(extra);
  }
  std::vector<char*> gargv;
  for (std::string& a : gargs) gargv.push_back(a.data());
  int gargc = static_cast<int>(gargv.size());

  quietOmpl();
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  std::fprintf(stderr, "bench_micro: building the %zu-point terrain map ...\n", points);
  makeFixture(points, seed, octomap_resolution);
  std::fprintf(stderr, "bench_micro: results digest %s\n", fixture().results_digest.c_str());
  std::fprintf(stderr, "bench_micro: %zu surfels, built in %.2f s; reference OctoMap: %s\n", fixture().map->size(),
               fixture().build_s,
               fixture().octomap
                   ? (std::to_string(fixture().octomap->leaves()) + " leaves of " + std::to_string(octomap_resolution) +
                      " m, built in " + std::to_string(fixture().octomap->buildSeconds()) + " s")
                         .c_str()
                   : "none (built without FCL and OctoMap)");

  benchmark::RegisterBenchmark("ValidityCheck/valid_state", BM_ValidityCheck_Valid);
  benchmark::RegisterBenchmark("ValidityCheck/valid_state_body", BM_ValidityCheck_ValidBody);
  if (fixture().octomap)
    benchmark::RegisterBenchmark("ValidityCheck/reference_fcl_octomap", BM_ValidityCheck_ReferenceFclOctomap);
  benchmark::RegisterBenchmark("ValidityCheck/uniform_state", BM_ValidityCheck_UniformState);
  benchmark::RegisterBenchmark("MotionCheck/1-5m", BM_MotionCheck);
  benchmark::RegisterBenchmark("SurfelSampler/sampleUniform", BM_SurfelSample);
  benchmark::RegisterBenchmark("StateSpace/distance", BM_Distance);
  benchmark::RegisterBenchmark("StateSpace/reference_compound_distance", BM_DistanceReferenceCompound);
  benchmark::RegisterBenchmark("SurfelMap/surfaceNear", BM_SurfaceNear);
  benchmark::RegisterBenchmark("SurfelMap/reference_kdtree_radius", BM_SurfaceNearReferenceKdTree);
  benchmark::Initialize(&gargc, gargv.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  if (json_path.empty()) return 0;
  nlohmann::json g;
  {
    std::ifstream f(gbench_json);
    if (!f) {
      std::fprintf(stderr, "bench_micro: Google Benchmark wrote no %s\n", gbench_json.c_str());
      return 1;
    }
    f >> g;
  }
  // Medians (ns), from the "_median" aggregates.
  std::map<std::string, nlohmann::json> medians;
  for (const auto& b : g.at("benchmarks")) {
    if (b.value("aggregate_name", "") != "median") continue;
    const std::string name = b.value("run_name", b.value("name", ""));
    double scale = 1.0;  // to ns
    const std::string unit = b.value("time_unit", "ns");
    if (unit == "us") scale = 1e3;
    if (unit == "ms") scale = 1e6;
    if (unit == "s") scale = 1e9;
    nlohmann::json r;
    r["median_ns"] = b.at("real_time").get<double>() * scale;
    r["median_cpu_ns"] = b.at("cpu_time").get<double>() * scale;
    // Google Benchmark divides a rate counter by the CPU time: per_metre is CPU time per metre. The real time
    // per metre is the real time per motion over the motions' mean length.
    if (b.contains("per_metre") && b.contains("mean_motion_m")) {
      r["median_cpu_ns_per_metre"] = b.at("per_metre").get<double>() * 1e9;
      r["median_ns_per_metre"] = r["median_ns"].get<double>() / b.at("mean_motion_m").get<double>();
    }
    for (const char* k : {"valid_fraction", "hit_fraction", "mean_motion_m"})
      if (b.contains(k)) r[k] = b.at(k);
    medians[name] = r;
  }
  nlohmann::json out;
  out["benchmark"] = "bench_micro";
  out["command"] = commandLine(argc, argv);
  out["machine"] = machineJson();
  out["map"] = {{"points", points}, {"surfels", fixture().map->size()}, {"voxel_m", 0.2},
                {"radius_m", 0.6},  {"build_s", fixture().build_s},     {"seed", seed}};
  out["references"] = {{"octomap", fixture().octomap ? nlohmann::json{{"resolution_m", octomap_resolution},
                                                                      {"leaves", fixture().octomap->leaves()},
                                                                      {"build_s", fixture().octomap->buildSeconds()}}
                                                     : nlohmann::json(nullptr)},
                       {"kdtree_agreement", fixture().kdtree_agreement}};
  out["results_digest"] = fixture().results_digest;
  out["repetitions"] = repetitions;
  out["results"] = medians;
  const auto target = [&](const std::string& name, double limit_ns) {
    nlohmann::json t;
    t["benchmark"] = name;
    t["target_ns"] = limit_ns;
    if (medians.count(name)) {
      const double v = medians[name]["median_ns"].get<double>();
      const double cpu = medians[name]["median_cpu_ns"].get<double>();
      t["median_ns"] = v;
      t["met"] = v < limit_ns;
      t["median_cpu_ns"] = cpu;
      t["met_cpu"] = cpu < limit_ns;
    } else {
      t["median_ns"] = nullptr;
      t["met"] = false;
      t["median_cpu_ns"] = nullptr;
      t["met_cpu"] = false;
    }
    return t;
  };
  // Reference time / surfel_nav's time, both medians of this run.
  const auto ratio = [&](const std::string& reference, const std::string& ours) -> nlohmann::json {
    if (!medians.count(reference) || !medians.count(ours)) return nullptr;
    return medians[reference]["median_ns"].get<double>() / medians[ours]["median_ns"].get<double>();
  };
  out["ratios"] = {
      {"validity_vs_reference_fcl_octomap", ratio("ValidityCheck/reference_fcl_octomap", "ValidityCheck/valid_state")},
      {"validity_body_vs_reference_fcl_octomap",
       ratio("ValidityCheck/reference_fcl_octomap", "ValidityCheck/valid_state_body")},
      {"surface_near_vs_reference_kdtree", ratio("SurfelMap/reference_kdtree_radius", "SurfelMap/surfaceNear")},
      {"distance_vs_reference_compound", ratio("StateSpace/reference_compound_distance", "StateSpace/distance")}};
  const auto perMetre = [&](const std::string& name, double limit_ns) {
    nlohmann::json t;
    t["benchmark"] = name;
    t["target_ns_per_metre"] = limit_ns;
    const bool have = medians.count(name) && medians[name].contains("median_ns_per_metre");
    for (const char* k : {"median_ns_per_metre", "median_cpu_ns_per_metre"})
      t[k] = have ? medians[name][k] : nlohmann::json(nullptr);
    t["met"] = have && medians[name]["median_ns_per_metre"].get<double>() <= limit_ns;
    t["met_cpu"] = have && medians[name]["median_cpu_ns_per_metre"].get<double>() <= limit_ns;
    return t;
  };
  const auto atLeast = [&](const char* key, double limit) {
    const nlohmann::json& r = out["ratios"][key];
    return nlohmann::json{{"ratio", r}, {"target", limit}, {"met", r.is_number() && r.get<double>() >= limit}};
  };
  out["targets"] = {{"validity_check", target("ValidityCheck/valid_state", 300.0)},
                    {"validity_check_uniform", target("ValidityCheck/uniform_state", 150.0)},
                    {"surface_near", target("SurfelMap/surfaceNear", 250.0)},
                    {"motion_check", perMetre("MotionCheck/1-5m", 3000.0)},
                    {"sample", target("SurfelSampler/sampleUniform", 500.0)},
                    {"validity_vs_reference", atLeast("validity_vs_reference_fcl_octomap", 50.0)}};
  out["google_benchmark"] = g;
  writeJson(json_path, out);
  std::remove(gbench_json.c_str());
  std::fprintf(stderr, "wrote %s\n", json_path.c_str());
  return 0;
}
