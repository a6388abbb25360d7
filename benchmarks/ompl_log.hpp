// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

// Reading and merging OMPL benchmark logs (the text format of ompl::tools::Benchmark::saveResultsToStream, which
// ompl_benchmark_statistics reads). bench_planners runs each planner configuration in its own child process
// (an OMPL assertion aborts the process, see BENCHMARKS.md) and merges the children's logs into one experiment.

#include <map>
#include <string>
#include <vector>

namespace surfel_nav {
namespace bench {

/// One planner's block of a log.
struct OmplLogPlanner {
  std::string name;
  std::vector<std::string> common;  ///< "key = value" lines
  /// Runs as property -> value (properties carry their type, e.g. "time REAL").
  std::vector<std::map<std::string, std::string>> runs;
  std::vector<std::string> progress_properties;  ///< empty when the planner reported none
  std::vector<std::string> progress_runs;        ///< one line per run (may be empty)
  bool progress_dropped = false;                 ///< merged blocks disagreed on the progress columns
};

/// A whole log: the lines before "<n> planners", then the planners.
struct OmplLog {
  std::vector<std::string> header;
  std::vector<OmplLogPlanner> planners;
};

/// Parses a log written by ompl::tools::Benchmark. Throws std::runtime_error on a malformed file.
OmplLog readOmplLog(const std::string& path);

/// Appends the runs (and progress lines) of `more` to `into`; both must be the same planner.
void appendRuns(OmplLogPlanner& into, const OmplLogPlanner& more);

/// Appends one run without progress data (e.g. a run whose process crashed).
void appendRun(OmplLogPlanner& into, const std::map<std::string, std::string>& run);

/// Writes the log; "<n> runs per planner" and "<t> seconds spent to collect the data" are set from the
/// arguments. Throws std::runtime_error.
void writeOmplLog(const std::string& path, const OmplLog& log, std::size_t runs_per_planner, double seconds);

}  // namespace bench
}  // namespace surfel_nav
