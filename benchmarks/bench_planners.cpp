// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers

// bench_planners: success rates of OMPL planners in the elevation state space, with the surfel sampler (SVSS)
// and with OMPL's uniform sampling, on random problems (paper Sec. IV-C, Fig. "benchmark_result").
//
// Problems: random start and goal on traversable surface, 40-100 m apart (scaled down on small maps), kept when
// a verification run of PRM* with surfel sampling finds an exact solution; saved to a file and reloaded, so every
// configuration plans the same problems. Every configuration runs through ompl::tools::Benchmark; one experiment
// (one OMPL log) per map x motion model x time budget, whose runs are the problems (a pre-run event sets each
// run's start and goal) and whose planners are the planner x sampler pairs (a planner-switch event sets the
// space's sampler). Exact: goal gap under 0.2 m; approximate: under 10 m (exact ones included), the gap being the
// 3-D distance from the path's end to the goal.
//
// Each planner configuration runs in a fork()ed child process that reports every run through a pipe and writes
// its own OMPL log; the parent merges the children's logs into the experiment's log. A child that dies is
// restarted after the problem it died on, which is recorded as a crash (status "Crash" in the log). (Debian's
// OMPL 1.5.2 is built with assertions, and its DubinsStateSpace aborted on some long curves; the elevation
// space now computes Dubins curves itself, src/ompl/dubins_space.hpp, but an abort inside any planner would
// still be contained here.)

#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/RandomNumbers.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "bench_common.hpp"
#include "ompl_log.hpp"
#include "surfel_nav/errors.hpp"
#include "surfel_nav/ompl/surfel_samplers.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace ot = ompl::tools;
using namespace surfel_nav;
using namespace surfel_nav::bench;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kExactGap = 0.2;    // paper: exact if the gap to the goal is under 0.2 m
constexpr double kApproxGap = 10.0;  // paper: approximate if under 10 m

struct Config {
  std::string planner;
  bool surfel = true;
  MotionModel model = MotionModel::SE2;
  double budget_s = 1.0;
  std::string label() const { return planner + "_" + (surfel ? "surfel" : "uniform"); }
};

/// One run, as a child reports it through its pipe (plain data).
struct RunResult {
  std::uint32_t problem = 0;
  std::int32_t status = 0;  ///< ob::PlannerStatus::StatusType
  std::uint8_t solved = 0, exact = 0, approximate = 0, crashed = 0;
  double gap_m = NAN, time_first_s = NAN, time_total_s = NAN, length_m = NAN, cost = NAN;
  std::string statusName() const {
    return crashed ? "Crash (process aborted)"
                   : ob::PlannerStatus(static_cast<ob::PlannerStatus::StatusType>(status)).asString();
  }
};

/// Times the first exact solution of a run: the planner's intermediate-solution callback when it reports one,
/// else the first moment its "best cost" progress property becomes finite (polled every 0.1 ms for the first
/// kFinePollS, every millisecond after: PRM* often solves within a millisecond, where a 1 ms poll would report
/// the poll's period), else (planners that stop at their first solution) the run's time.
class FirstSolutionTimer {
public:
  void start(const ob::PlannerPtr& planner, const ob::ProblemDefinitionPtr& pdef) {
    stop();
    t0_ = Clock::now();
    first_ = -1.0;
    pdef->setIntermediateSolutionCallback(
        [this](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) { mark(); });
    const auto& props = planner->getPlannerProgressProperties();
    const auto it = props.find("best cost REAL");
    if (it == props.end()) return;
    ob::Planner::PlannerProgressProperty prop = it->second;
    running_ = true;
    poller_ = std::thread([this, prop] {
      while (running_) {
        const double c = std::strtod(prop().c_str(), nullptr);
        if (std::isfinite(c)) {
          mark();
          return;
        }
        const bool early = std::chrono::duration<double>(Clock::now() - t0_).count() < kFinePollS;
        std::this_thread::sleep_for(early ? std::chrono::microseconds(100) : std::chrono::microseconds(1000));
      }
    });
  }
  /// Seconds to the first solution, or -1 if none was seen.
  double stop() {
    running_ = false;
    if (poller_.joinable()) poller_.join();
    std::lock_guard<std::mutex> lock(mutex_);
    return first_;
  }
  ~FirstSolutionTimer() { stop(); }

private:
  static constexpr double kFinePollS = 0.02;
  void mark() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (first_ < 0.0) first_ = std::chrono::duration<double>(Clock::now() - t0_).count();
  }
  Clock::time_point t0_;
  double first_ = -1.0;
  std::mutex mutex_;
  std::atomic<bool> running_{false};
  std::thread poller_;
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string fmtBudget(double b) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", b);
  return buf;
}

nlohmann::json summarise(const Config& c, const std::vector<RunResult>& runs, const std::string& map_name) {
  std::vector<double> times, lengths, costs;
  std::size_t exact = 0, approx = 0, solved = 0;
  std::size_t crashed = 0;
  for (const RunResult& r : runs) {
    crashed += r.crashed;
    solved += r.solved;
    approx += r.approximate;
    if (r.exact) {
      ++exact;
      if (std::isfinite(r.time_first_s)) times.push_back(r.time_first_s);
      lengths.push_back(r.length_m);
      costs.push_back(r.cost);
    }
  }
  nlohmann::json j;
  j["map"] = map_name;
  j["planner"] = c.planner;
  j["sampler"] = c.surfel ? "surfel" : "uniform";
  j["model"] = toString(c.model);
  j["time_budget_s"] = c.budget_s;
  j["problems"] = runs.size();
  j["exact"] = exact;
  j["approximate"] = approx;
  j["solved_any"] = solved;
  j["crashed"] = crashed;
  j["exact_rate"] = runs.empty() ? 0.0 : static_cast<double>(exact) / runs.size();
  j["approximate_rate"] = runs.empty() ? 0.0 : static_cast<double>(approx) / runs.size();
  j["median_time_s"] = numberOrNull(median(times));
  j["median_length_m"] = numberOrNull(median(lengths));
  j["median_cost"] = numberOrNull(median(costs));
  return j;
}

/// Access to a planner's progress-property table (protected in ob::Planner), through a pointer to member.
struct ProgressAccess : ob::Planner {
  static ob::Planner::PlannerProgressProperties& of(ob::Planner& p) {
    return p.*(&ProgressAccess::plannerProgressProperties_);
  }
};

/// Progress properties that OMPL 1.5.2's Benchmark must not read: its progress thread calls them while the planner
/// runs, and BIT*'s vertex and free-sample counts walk the nearest-neighbour structures the planner is modifying (a
/// data race that crashed runs with a segmentation fault in GNAT::list()).
const std::vector<std::string>& unsafeProgressProperties() {
  static const std::vector<std::string> names = {"current free states INTEGER", "current graph vertices INTEGER"};
  return names;
}

/// What runConfig needs: the map, the planner on it for one motion model, and the snapped problems.
struct Experiment {
  const LoadedMap* map = nullptr;
  SurfelPlanner* sp = nullptr;
  PlannerOptions options;  ///< the library's query set-up (region, guide, goal heading) each configuration uses
  const std::vector<SnappedPose>* starts = nullptr;
  const std::vector<SnappedPose>* goals = nullptr;
  std::string name;  ///< experiment name, e.g. hills_se2_1s
};

/// Sets problem i up as SurfelPlanner::plan() does (SurfelPlanner::prepare: start, SurfelGoal, the query's
/// sampling); the problems are verified, so their start and goal share a region.
void setProblem(const Experiment& e, std::size_t i) {
  const PreparedQuery q = e.sp->prepare((*e.starts)[i].pose, (*e.goals)[i].pose);
  if (!q.reachable) throw std::runtime_error("problem " + std::to_string(i) + ": " + q.message);
}

/// In the child: benchmarks configuration `c` on problems [first, n) with ompl::tools::Benchmark, writes each
/// run to `fd` as it completes and the OMPL log to `log_path`.
void runConfig(const Experiment& shared, const Config& c, std::size_t first, int fd, const std::string& log_path) {
  // This configuration's own planner: the sampler (surfel or uniform) is part of the query set-up.
  PlannerOptions options = shared.options;
  options.planner = c.planner;
  options.surfel_sampling = c.surfel;
  options.time_s = c.budget_s;
  SurfelPlanner sp(shared.map->map, shared.sp->robot(), options);
  Experiment e = shared;
  e.sp = &sp;
  const std::shared_ptr<og::SimpleSetup>& ss = sp.simpleSetup();
  const ob::SpaceInformationPtr& si = ss->getSpaceInformation();
  const ob::ProblemDefinitionPtr& pdef = ss->getProblemDefinition();
  const std::size_t n = e.starts->size();

  setProblem(e, first);
  ss->setPlanner(allocatePlanner(si, c.planner));
  sp.configurePlanner(*ss->getPlanner());
  ss->setup();

  ot::Benchmark bench(*ss, e.name);
  bench.addExperimentParameter("map", "ENUM", e.map->name);
  bench.addExperimentParameter("model", "ENUM", toString(c.model));
  bench.addExperimentParameter("time_budget", "REAL", fmtBudget(c.budget_s));
  bench.addExperimentParameter("voxel", "REAL", std::to_string(e.map->map->params().sampling_voxel_m));
  bench.addExperimentParameter("radius", "REAL", std::to_string(e.map->map->params().neighbor_radius_m));
  ob::PlannerPtr planner = allocatePlanner(si, c.planner);
  sp.configurePlanner(*planner);
  planner->setName(c.label());
  for (const std::string& name : unsafeProgressProperties()) ProgressAccess::of(*planner).erase(name);
  bench.addPlanner(planner);

  std::size_t run = first;
  FirstSolutionTimer timer;
  bench.setPreRunEvent([&](const ob::PlannerPtr& p) {
    setProblem(e, run);
    p->clear();  // forget anything set up for the previous problem
    // Benchmark simplifies every solution with the SimpleSetup's simplifier, which OMPL 1.5.2 leaves null here
    // and which must know the current goal: one per problem.
    ss->getPathSimplifier() =
        std::make_shared<og::PathSimplifier>(si, pdef->getGoal(), pdef->getOptimizationObjective());
    timer.start(p, pdef);
  });
  bench.setPostRunEvent([&](const ob::PlannerPtr& p, ot::Benchmark::RunProperties& props) {
    const double first_time = timer.stop();
    RunResult r;
    r.problem = static_cast<std::uint32_t>(run);
    r.status = std::stoi(props["status ENUM"]);
    r.time_total_s = std::stod(props["time REAL"]);
    r.solved = ss->haveSolutionPath();
    if (r.solved) {
      const std::vector<Eigen::Vector4d> states = densify(sp, ss->getSolutionPath());
      r.gap_m = (states.back().head<3>() - (*e.goals)[run].pose.head<3>()).norm();
      const double start_gap = (states.front().head<3>() - (*e.starts)[run].pose.head<3>()).norm();
      if (start_gap > 1e-6)
        std::fprintf(stderr, "warning: %s run %zu: path starts %.3f m from the problem's start\n", p->getName().c_str(),
                     run, start_gap);
      r.exact = ss->haveExactSolutionPath() && r.gap_m < kExactGap + 1e-9;
      r.approximate = r.gap_m < kApproxGap;
      r.length_m = polylineLength(states);
      r.cost = sp.pathCost(states);
      if (r.exact) r.time_first_s = first_time >= 0.0 ? std::min(first_time, r.time_total_s) : r.time_total_s;
    }
    props["problem INTEGER"] = std::to_string(run);
    if (std::isfinite(r.gap_m)) props["goal gap REAL"] = std::to_string(r.gap_m);
    props["paper exact BOOLEAN"] = r.exact ? "1" : "0";
    props["paper approximate BOOLEAN"] = r.approximate ? "1" : "0";
    if (std::isfinite(r.time_first_s)) props["time to first solution REAL"] = std::to_string(r.time_first_s);
    if (std::isfinite(r.length_m)) props["surface length REAL"] = std::to_string(r.length_m);
    if (std::isfinite(r.cost)) props["surfel cost REAL"] = std::to_string(r.cost);
    const char* bytes = reinterpret_cast<const char*>(&r);
    for (std::size_t done = 0; done < sizeof(r);) {
      const ssize_t w = write(fd, bytes + done, sizeof(r) - done);
      if (w <= 0) _exit(3);
      done += static_cast<std::size_t>(w);
    }
    ++run;
  });
  ot::Benchmark::Request req(c.budget_s, 4096.0, static_cast<unsigned int>(n - first), 0.05, false, false, true);
  bench.benchmark(req);
  if (!bench.saveResultsToFile(log_path.c_str())) _exit(4);
}

/// Runs configuration `c` on all problems, each segment in a child; a child that dies is restarted after the
/// problem it died on. Returns the runs and appends the merged log block to `log` (header from the first child).
std::vector<RunResult> runConfigInChildren(const Experiment& e, const Config& c, const std::string& tmp_prefix,
                                           OmplLog& log, double* seconds, std::vector<std::string>* crash_notes) {
  const std::size_t n = e.starts->size();
  std::vector<RunResult> runs;
  OmplLogPlanner block;
  block.name = "geometric_" + c.label();
  std::size_t first = 0;
  int segment = 0;
  while (first < n) {
    const std::string part = tmp_prefix + ".part" + std::to_string(segment++);
    const std::string err_path = part + ".stderr";
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::fflush(stdout);
    std::fflush(stderr);
    const auto t0 = Clock::now();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      close(fds[0]);
      if (!std::freopen(err_path.c_str(), "w", stderr)) _exit(5);
      try {
        runConfig(e, c, first, fds[1], part);
      } catch (const std::exception& ex) {
        std::fprintf(stderr, "%s\n", ex.what());
        std::fflush(stderr);
        _exit(6);
      }
      std::fflush(stderr);
      close(fds[1]);
      _exit(0);
    }
    close(fds[1]);
    std::size_t got = 0;
    for (;;) {
      RunResult r;
      char* bytes = reinterpret_cast<char*>(&r);
      std::size_t done = 0;
      while (done < sizeof(r)) {
        const ssize_t k = read(fds[0], bytes + done, sizeof(r) - done);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        done += static_cast<std::size_t>(k);
      }
      if (done < sizeof(r)) break;
      runs.push_back(r);
      ++got;
    }
    close(fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    *seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    // The child's messages (OMPL errors, the assertion that killed it).
    std::string err_text;
    {
      std::ifstream ef(err_path);
      std::stringstream ss;
      ss << ef.rdbuf();
      err_text = ss.str();
    }
    std::remove(err_path.c_str());
    if (!err_text.empty()) std::fprintf(stderr, "%s", err_text.c_str());
    const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0 && got == n - first;
    if (clean || WIFEXITED(status)) {
      try {
        OmplLog part_log = readOmplLog(part);
        if (log.header.empty()) log.header = part_log.header;
        if (!part_log.planners.empty()) appendRuns(block, part_log.planners.front());
      } catch (const std::exception& ex) {
        std::fprintf(stderr, "warning: %s\n", ex.what());
      }
      std::remove(part.c_str());
    }
    if (clean) break;
    if (WIFEXITED(status) && got == 0)
      throw std::runtime_error(c.label() + ": child exited with status " + std::to_string(WEXITSTATUS(status)) +
                               (err_text.empty() ? std::string() : ": " + err_text));
    // Died during problem first + got: record it as a crash, keep the partial log, go on after it.
    const std::size_t crashed = first + got;
    std::string why = WIFSIGNALED(status) ? std::string("signal ") + std::to_string(WTERMSIG(status)) + " (" +
                                                strsignal(WTERMSIG(status)) + ")"
                                          : "exit status " + std::to_string(WEXITSTATUS(status));
    std::string last_line = err_text;
    while (!last_line.empty() && last_line.back() == '\n') last_line.pop_back();
    if (last_line.find('\n') != std::string::npos) last_line = last_line.substr(last_line.rfind('\n') + 1);
    crash_notes->push_back(e.name + " " + c.label() + " problem " + std::to_string(crashed) + ": " + why +
                           (last_line.empty() ? "" : ": " + last_line));
    std::fprintf(stderr, "  %s: child died on problem %zu (%s); recorded as a crash, continuing\n", c.label().c_str(),
                 crashed, why.c_str());
    if (WIFSIGNALED(status)) {
      // The partial log of a killed child was never written: the runs it reported have no log entry.
      std::map<std::string, std::string> empty;
      for (std::size_t k = first; k < crashed; ++k) {
        std::map<std::string, std::string> run;
        const RunResult& r = runs[runs.size() - (crashed - k)];
        run["problem INTEGER"] = std::to_string(k);
        run["status ENUM"] = std::to_string(r.status);
        run["solved BOOLEAN"] = r.exact ? "1" : "0";
        run["time REAL"] = std::to_string(r.time_total_s);
        run["paper exact BOOLEAN"] = r.exact ? "1" : "0";
        run["paper approximate BOOLEAN"] = r.approximate ? "1" : "0";
        if (std::isfinite(r.time_first_s)) run["time to first solution REAL"] = std::to_string(r.time_first_s);
        if (std::isfinite(r.length_m)) run["surface length REAL"] = std::to_string(r.length_m);
        if (std::isfinite(r.gap_m)) run["goal gap REAL"] = std::to_string(r.gap_m);
        appendRun(block, run);
      }
    }
    RunResult r;
    r.problem = static_cast<std::uint32_t>(crashed);
    r.status = ob::PlannerStatus::CRASH;
    r.crashed = 1;
    runs.push_back(r);
    std::map<std::string, std::string> run;
    run["problem INTEGER"] = std::to_string(crashed);
    run["status ENUM"] = std::to_string(static_cast<int>(ob::PlannerStatus::CRASH));
    run["solved BOOLEAN"] = "0";
    run["time REAL"] = std::to_string(c.budget_s);
    run["paper exact BOOLEAN"] = "0";
    run["paper approximate BOOLEAN"] = "0";
    appendRun(block, run);
    first = crashed + 1;
  }
  log.planners.push_back(std::move(block));
  return runs;
}

/// The set's unreachable queries through SurfelPlanner::plan() with the query options (issue 11: answered in
/// under 50 ms once the map is built). The planner's construction, which computes the regions once, is timed
/// apart from the answers.
nlohmann::json timeUnreachable(const LoadedMap& m, const PlannerOptions& options, const std::vector<Problem>& queries) {
  nlohmann::json j;
  j["queries"] = queries.size();
  if (queries.empty()) return j;
  const auto t0 = Clock::now();
  SurfelPlanner planner(m.map, m.robot, options);
  j["planner_construction_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<double> answers;
  std::size_t refused = 0, planned = 0, snap_refused = 0;
  for (const Problem& q : queries) {
    const auto t = Clock::now();
    try {
      const PlanResult r = planner.plan(q.start, q.goal);
      (r.unreachable ? refused : planned) += 1;
    } catch (const PlanningError&) {
      ++snap_refused;  // a start or goal the planner cannot stand on: refused too, also without planning
    }
    answers.push_back(std::chrono::duration<double>(Clock::now() - t).count());
  }
  j["refused_unreachable"] = refused;
  j["refused_snap"] = snap_refused;
  j["planned"] = planned;
  j["median_answer_s"] = median(answers);
  j["max_answer_s"] = *std::max_element(answers.begin(), answers.end());
  std::fprintf(stderr,
               "unreachable: %zu queries, %zu refused as unreachable, %zu at the snap, %zu planned; max %.4f s\n",
               queries.size(), refused, snap_refused, planned, j["max_answer_s"].get<double>());
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  MapOptions map_opt;
  ProblemOptions prob_opt;
  prob_opt.count = 100;
  std::string problems_file, out_dir = "bench_out", json_path,
                             planners_arg = "RRTstar,PRMstar,RRTConnect,BITstar,LazyPRMstar";
  std::string samplers_arg = "surfel,uniform", models_arg = "se2,dubins", budgets_arg = "1,5", tag;
  double time_s = 0.0;
  std::uint64_t seed = 1;
  bool generate_only = false;

  CLI::App app{
      "Success rates of OMPL planners in the elevation state space with surfel sampling (SVSS) and with "
      "uniform sampling, on verified random problems (paper Sec. IV-C). Writes one OMPL benchmark log per "
      "map x model x budget (ompl_benchmark_statistics turns them into a Planner Arena database), a CSV of "
      "every run, a CSV and a JSON summary per configuration."};
  addMapOptions(app, map_opt);
  addProblemOptions(app, prob_opt, problems_file);
  app.add_option("--planners", planners_arg, "Comma-separated OMPL planners")->capture_default_str();
  app.add_option("--samplers", samplers_arg, "surfel, uniform (comma-separated)")->capture_default_str();
  app.add_option("--models", models_arg, "se2, dubins, reeds_shepp (comma-separated)")->capture_default_str();
  app.add_option("--budgets", budgets_arg, "Comma-separated time budgets per problem [s]")->capture_default_str();
  app.add_option("--time", time_s, "One time budget per problem [s] (overrides --budgets)");
  PlannerOptions query_options;
  app.add_option("--guide-fraction", query_options.guide_sampling_fraction,
                 "planner.guide_sampling_fraction of the surfel configurations (0: no route guide)")
      ->capture_default_str();
  app.add_option("--guide-window", query_options.guide_window_m, "planner.guide_window_m [m]")->capture_default_str();
  app.add_option("--range", query_options.range_m, "planner.range_m [m] (0: OMPL's default)")->capture_default_str();
  app.add_option("--heading-tolerance", query_options.goal_heading_tolerance_deg,
                 "planner.goal_heading_tolerance_deg [deg] (180: any heading)")
      ->capture_default_str();
  app.add_option("--restrict-region", query_options.restrict_to_start_region,
                 "planner.restrict_to_start_region (true/false)")
      ->capture_default_str();
  app.add_option("--seed", seed, "Seed of the problem generator and of OMPL's random numbers")->capture_default_str();
  app.add_option("--out", out_dir, "Output directory (logs, CSV, problems)")->capture_default_str();
  app.add_option("--json", json_path, "Summary JSON (default: OUT/planners_<map>[_<tag>].json)");
  app.add_flag("--generate-only", generate_only, "Generate (or load) and save the problems, then stop");
  app.add_option("--tag", tag, "Suffix of the output file names (to keep several runs on one map apart)");
  CLI11_PARSE(app, argc, argv);

  quietOmpl();
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  prob_opt.seed = seed;
  try {
    std::vector<double> budgets;
    if (time_s > 0.0)
      budgets = {time_s};
    else
      for (const std::string& b : splitList(budgets_arg)) budgets.push_back(std::stod(b));
    std::vector<std::string> planner_names = splitList(planners_arg);
    std::vector<bool> samplers;
    for (const std::string& s : splitList(samplers_arg)) {
      if (s != "surfel" && s != "uniform") throw ParameterError("unknown sampler '" + s + "' (surfel, uniform)");
      samplers.push_back(s == "surfel");
    }
    std::vector<MotionModel> models;
    for (const std::string& m : splitList(models_arg)) models.push_back(parseMotionModel(m));
    for (std::string& p : planner_names) p = canonicalPlannerName(p);  // throws for an unknown name
    if (budgets.empty() || planner_names.empty() || samplers.empty() || models.empty())
      throw ParameterError("nothing to benchmark: empty --planners, --samplers, --models or --budgets");
    for (const double b : budgets)
      if (!(b > 0.0)) throw ParameterError("time budgets must be > 0 s");
    makeDirs(out_dir);

    const LoadedMap m = loadMap(map_opt);
    const std::string suffix = tag.empty() ? "" : "_" + slug(tag);
    const std::string base = out_dir + "/planners_" + slug(m.name) + suffix;
    const ProblemSet problems =
        loadOrGenerateProblems(m, prob_opt, problems_file, out_dir + "/problems_" + slug(m.name) + ".json");
    if (generate_only) return 0;
    if (problems.problems.empty()) throw PlanningError("no problem to benchmark");
    const nlohmann::json unreachable = timeUnreachable(m, query_options, problems.unreachable);
    const std::size_t n = problems.problems.size();

    std::vector<std::pair<Config, std::vector<RunResult>>> results;
    std::vector<std::string> logs, crash_notes;
    std::string runs_csv =
        "map,model,time_budget_s,planner,sampler,problem,status,solved,exact,approximate,goal_gap_m,time_first_s,"
        "time_total_s,length_m,cost\n";
    const auto cell = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string(); };

    for (const MotionModel model : models) {
      RobotModel robot = m.robot;
      robot.motion_model = model;
      PlannerOptions popt;
      popt.planner = planner_names.front();
      SurfelPlanner sp(m.map, robot, popt);
      // Snap every problem once (the same for every planner); set up before the children fork.
      std::vector<SnappedPose> starts(n), goals(n);
      for (std::size_t i = 0; i < n; ++i) {
        starts[i] = sp.snap(problems.problems[i].start, "start");
        goals[i] = sp.snap(problems.problems[i].goal, "goal");
      }
      sp.simpleSetup()->getSpaceInformation()->setup();

      for (const double budget : budgets) {
        Experiment e;
        e.map = &m;
        e.sp = &sp;
        e.options = query_options;
        e.starts = &starts;
        e.goals = &goals;
        e.name = m.name + "_" + toString(model) + "_" + fmtBudget(budget) + "s";
        const std::string log_path = out_dir + "/" + slug(e.name) + suffix + ".log";
        OmplLog log;
        double seconds = 0.0;
        for (const std::string& name : planner_names)
          for (const bool surfel : samplers) {
            const Config c{name, surfel, model, budget};
            std::fprintf(stderr, "  %s: %s ...\n", e.name.c_str(), c.label().c_str());
            std::vector<RunResult> runs = runConfigInChildren(e, c, log_path, log, &seconds, &crash_notes);
            for (const RunResult& r : runs) {
              runs_csv += m.name + "," + toString(model) + "," + fmtBudget(budget) + "," + c.planner + "," +
                          (c.surfel ? "surfel" : "uniform") + "," + std::to_string(r.problem) + "," + r.statusName() +
                          "," + std::to_string(r.solved) + "," + std::to_string(r.exact) + "," +
                          std::to_string(r.approximate) + "," + cell(r.gap_m) + "," + cell(r.time_first_s) + "," +
                          cell(r.time_total_s) + "," + cell(r.length_m) + "," + cell(r.cost) + "\n";
            }
            const nlohmann::json s = summarise(c, runs, m.name);
            std::fprintf(
                stderr,
                "  %-24s %-7s %4gs: exact %zu/%zu, approx %zu/%zu, crashed %zu, median first %s s, length %s m\n",
                c.label().c_str(), toString(model).c_str(), budget, s["exact"].get<std::size_t>(), n,
                s["approximate"].get<std::size_t>(), n, s["crashed"].get<std::size_t>(),
                s["median_time_s"].dump().c_str(), s["median_length_m"].dump().c_str());
            results.push_back({c, std::move(runs)});
          }
        writeOmplLog(log_path, log, n, seconds);
        logs.push_back(log_path);
      }
    }

    // Outputs.
    nlohmann::json configs = nlohmann::json::array();
    std::string summary_csv =
        "map,planner,sampler,model,time_budget_s,problems,exact,approximate,crashed,median_time_s,median_length_m,"
        "median_cost\n";
    for (const auto& [c, runs] : results) {
      const nlohmann::json s = summarise(c, runs, m.name);
      configs.push_back(s);
      const auto jc = [](const nlohmann::json& v) { return v.is_null() ? std::string() : v.dump(); };
      summary_csv += m.name + "," + c.planner + "," + (c.surfel ? "surfel" : "uniform") + "," + toString(c.model) +
                     "," + fmtBudget(c.budget_s) + "," + std::to_string(runs.size()) + "," + s["exact"].dump() + "," +
                     s["approximate"].dump() + "," + s["crashed"].dump() + "," + jc(s["median_time_s"]) + "," +
                     jc(s["median_length_m"]) + "," + jc(s["median_cost"]) + "\n";
    }
    writeText(base + "_runs.csv", runs_csv);
    writeText(base + ".csv", summary_csv);
    nlohmann::json out = experimentJson("bench_planners", argc, argv, m);
    nlohmann::json pj = problemSummary(problems, n);
    std::vector<double> d;
    for (const Problem& p : problems.problems) d.push_back(p.distance_m);
    pj["median_distance_m"] = median(d);
    out["problems"] = pj;
    out["problem_class"] = problems.options.problem_class;
    out["unreachable"] = unreachable;
    out["exact_gap_m"] = kExactGap;
    out["query_setup"] = {{"guide_sampling_fraction", query_options.guide_sampling_fraction},
                          {"guide_radius_m", query_options.guide_radius_m},
                          {"guide_window_m", query_options.guide_window_m},
                          {"range_m", query_options.range_m},
                          {"goal_heading_tolerance_deg", query_options.goal_heading_tolerance_deg},
                          {"restrict_to_start_region", query_options.restrict_to_start_region},
                          {"note",
                           "every configuration sets its problems up with SurfelPlanner::prepare, as plan() "
                           "does; the uniform configurations have no route guide"}};
    out["approximate_gap_m"] = kApproxGap;
    out["seed"] = seed;
    out["tag"] = tag;
    out["logs"] = logs;
    out["crashes"] = crash_notes;
    out["runs_csv"] = base + "_runs.csv";
    out["summary_csv"] = base + ".csv";
    out["configurations"] = configs;
    const std::string json_out = json_path.empty() ? base + ".json" : json_path;
    writeJson(json_out, out);
    std::fprintf(stderr, "wrote %s, %s, %zu OMPL logs\n", json_out.c_str(), (base + ".csv").c_str(), logs.size());
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "bench_planners: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_planners: %s\n", e.what());
    return 1;
  }
  return 0;
}
