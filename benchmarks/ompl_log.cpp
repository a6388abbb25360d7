// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "ompl_log.hpp"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bench_common.hpp"

namespace surfel_nav {
namespace bench {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// "<n> <what>" -> n, checking the words.
std::size_t count(const std::string& line, const std::string& what, const std::string& path) {
  if (!endsWith(line, " " + what)) throw std::runtime_error(path + ": expected '<n> " + what + "', got '" + line + "'");
  return static_cast<std::size_t>(std::strtoull(line.c_str(), nullptr, 10));
}

std::vector<std::string> splitRun(const std::string& line) {
  std::vector<std::string> values;
  std::size_t pos = 0;
  while (pos < line.size()) {
    const std::size_t semi = line.find(';', pos);
    if (semi == std::string::npos) break;
    std::string v = line.substr(pos, semi - pos);
    if (!v.empty() && v.front() == ' ') v.erase(0, 1);
    values.push_back(v);
    pos = semi + 1;
  }
  return values;
}

}  // namespace

OmplLog readOmplLog(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);) lines.push_back(line);
  OmplLog log;
  std::size_t i = 0;
  // Header: up to and including the enum description (after the |>>> that ends the setup info).
  bool in_setup = false, enums_seen = false;
  for (; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l == "<<<|") in_setup = true;
    if (in_setup) {
      log.header.push_back(l);
      if (l == "|>>>") in_setup = false;
      continue;
    }
    if (enums_seen && endsWith(l, " planners")) break;
    if (endsWith(l, " enum type") || endsWith(l, " enum types")) {
      const std::size_t n = std::strtoull(l.c_str(), nullptr, 10);
      log.header.push_back(l);
      for (std::size_t k = 0; k < n && i + 1 < lines.size(); ++k) log.header.push_back(lines[++i]);
      enums_seen = true;
      continue;
    }
    log.header.push_back(l);
  }
  if (i >= lines.size()) throw std::runtime_error(path + ": no '<n> planners' line");
  const std::size_t planners = count(lines[i++], "planners", path);
  const auto next = [&]() -> const std::string& {
    if (i >= lines.size()) throw std::runtime_error(path + ": truncated");
    return lines[i++];
  };
  for (std::size_t p = 0; p < planners; ++p) {
    OmplLogPlanner pl;
    pl.name = next();
    const std::size_t nc = count(next(), "common properties", path);
    for (std::size_t k = 0; k < nc; ++k) pl.common.push_back(next());
    const std::size_t np = count(next(), "properties for each run", path);
    std::vector<std::string> props;
    for (std::size_t k = 0; k < np; ++k) props.push_back(next());
    const std::size_t nr = count(next(), "runs", path);
    for (std::size_t r = 0; r < nr; ++r) {
      const std::vector<std::string> values = splitRun(next());
      std::map<std::string, std::string> run;
      for (std::size_t k = 0; k < props.size() && k < values.size(); ++k)
        if (!values[k].empty()) run[props[k]] = values[k];
      pl.runs.push_back(std::move(run));
    }
    std::string l = next();
    if (endsWith(l, " progress properties for each run")) {
      const std::size_t npp = count(l, "progress properties for each run", path);
      for (std::size_t k = 0; k < npp; ++k) pl.progress_properties.push_back(next());
      const std::size_t npr = count(next(), "runs", path);
      for (std::size_t r = 0; r < npr; ++r) pl.progress_runs.push_back(next());
      l = next();
    }
    if (l != ".") throw std::runtime_error(path + ": expected '.' after planner " + pl.name + ", got '" + l + "'");
    log.planners.push_back(std::move(pl));
  }
  return log;
}

void appendRuns(OmplLogPlanner& into, const OmplLogPlanner& more) {
  if (into.common.empty()) into.common = more.common;
  if (into.runs.empty() && !into.progress_dropped) {
    into.progress_properties = more.progress_properties;
  } else if (into.progress_properties != more.progress_properties) {
    into.progress_dropped = true;  // different progress columns cannot share one table: keep none
  }
  if (into.progress_dropped) {
    into.progress_properties.clear();
    into.progress_runs.clear();
  } else {
    into.progress_runs.resize(into.runs.size());
    for (std::size_t k = 0; k < more.runs.size(); ++k)
      into.progress_runs.push_back(k < more.progress_runs.size() ? more.progress_runs[k] : std::string());
  }
  for (const auto& r : more.runs) into.runs.push_back(r);
}

void appendRun(OmplLogPlanner& into, const std::map<std::string, std::string>& run) {
  into.runs.push_back(run);
  if (!into.progress_dropped) into.progress_runs.resize(into.runs.size());
}

void writeOmplLog(const std::string& path, const OmplLog& log, std::size_t runs_per_planner, double seconds) {
  std::ostringstream out;
  for (const std::string& l : log.header) {
    if (endsWith(l, " runs per planner"))
      out << runs_per_planner << " runs per planner\n";
    else if (endsWith(l, " seconds spent to collect the data"))
      out << seconds << " seconds spent to collect the data\n";
    else
      out << l << "\n";
  }
  out << log.planners.size() << " planners\n";
  for (const OmplLogPlanner& pl : log.planners) {
    out << pl.name << "\n" << pl.common.size() << " common properties\n";
    for (const std::string& c : pl.common) out << c << "\n";
    std::set<std::string> props;
    for (const auto& r : pl.runs)
      for (const auto& kv : r) props.insert(kv.first);
    out << props.size() << " properties for each run\n";
    for (const std::string& p : props) out << p << "\n";
    out << pl.runs.size() << " runs\n";
    for (const auto& r : pl.runs) {
      for (const std::string& p : props) {
        const auto it = r.find(p);
        if (it != r.end()) out << it->second;
        out << "; ";
      }
      out << "\n";
    }
    if (!pl.progress_properties.empty()) {
      out << pl.progress_properties.size() << " progress properties for each run\n";
      for (const std::string& p : pl.progress_properties) out << p << "\n";
      out << pl.runs.size() << " runs\n";
      for (std::size_t k = 0; k < pl.runs.size(); ++k)
        out << (k < pl.progress_runs.size() ? pl.progress_runs[k] : "") << "\n";
    }
    out << ".\n";
  }
  writeText(path, out.str());
}

}  // namespace bench
}  // namespace surfel_nav
