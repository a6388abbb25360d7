// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "mapping.hpp"

#include <surfel_nav/io/cloud_io.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "progress.hpp"

namespace surfel_nav::tools {
namespace {

std::string pct(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * f);
  return buf;
}

std::string num(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double roundUp(double v, double step) { return std::ceil(v / step - 1e-9) * step; }

}  // namespace

BuiltMap buildMapFromCloud(const std::string& cloud_path, const SurfelMapParams& params) {
  BuiltMap out;
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(cloud_path, ec);
  const bool terminal = stderrIsTerminal();
  // 12 bytes a point in the smallest encoding: a file this large holds more than kProgressPoints points.
  PhaseDisplay progress(terminal && !ec && bytes > 12 * kProgressPoints);
  progress.phase("reading");
  std::vector<Eigen::Vector3d> points = loadCloud(cloud_path);
  out.read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.enable(terminal && points.size() > kProgressPoints);
  std::string phase;
  // Handed over: the build releases the cloud once gridded (the cloud and the map are not both held).
  out.map =
      std::make_shared<const SurfelMap>(SurfelMap::build(std::move(points), params, [&](const char* name, double f) {
        if (phase != name)
          progress.phase(phase = name, f);  // one line per phase of the build, with its time
        else
          progress.fraction(f);
      }));
  progress.finish();
  out.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double pointDensity(const SurfelMap& map) {
  if (map.empty()) return 0.0;
  // The median neighbourhood: points within r_s of a surfel centre, over the disc pi r_s^2 of a surface.
  std::vector<std::uint32_t> counts;
  counts.reserve(map.size());
  for (const Surfel& s : map.surfels()) counts.push_back(s.num_neighbors);
  std::nth_element(counts.begin(), counts.begin() + counts.size() / 2, counts.end());
  const double r = map.params().neighbor_radius_m;
  return counts[counts.size() / 2] / (M_PI * r * r);
}

std::vector<std::string> checkMap(const SurfelMap& map, const Traversability* trav) {
  std::vector<std::string> w;
  const SurfelMapParams& p = map.params();
  const std::size_t n = map.size();
  if (n == 0) {
    w.push_back("the map has no surfel at all");
    return w;
  }
  const double density = pointDensity(map);
  std::size_t too_few = 0;
  for (const Surfel& s : map.surfels()) too_few += (s.failed & kTooFewPoints) ? 1 : 0;
  if (too_few * 2 > n) {
    // Expected neighbours ~ density x pi r_s^2: aim at twice min_neighbors.
    const double r = density > 0 ? std::sqrt(2.0 * p.min_neighbors / (M_PI * density)) : 0.0;
    const double rs = std::max(p.neighbor_radius_m, roundUp(r, 0.1));
    const double ds = std::max(p.sampling_voxel_m, roundUp(rs / 3.0, 0.1));
    std::ostringstream m;
    m << pct(static_cast<double>(too_few) / n) << " of the surfels have fewer than min_neighbors = " << p.min_neighbors
      << " points within neighbor_radius_m = " << p.neighbor_radius_m << " m: this cloud has about "
      << num(density, density < 10 ? 1 : 0) << " points/m^2; increase map.neighbor_radius_m (try " << num(rs, 1)
      << ") and map.sampling_voxel_m (try " << num(ds, 1) << ") in a --config file (see --print-config)";
    w.push_back(m.str());
  }
  std::size_t traversable = 0;
  // The four critics, then the headroom (CriticFlag bits 0-3 and 5).
  constexpr int kReasons = 5;
  const std::uint8_t bits[kReasons] = {kTiltFailed, kRoughnessFailed, kHeightDiffFailed, kClearanceFailed, kNoHeadroom};
  std::size_t fails[kReasons] = {0, 0, 0, 0, 0};
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint8_t f = trav ? trav->failed(i) : map.surfel(i).failed;
    if (f == 0) ++traversable;
    if (f & kTooFewPoints) continue;
    for (int b = 0; b < kReasons; ++b) fails[b] += (f & bits[b]) ? 1u : 0u;
  }
  const CriticParams& c = trav ? trav->robot().critics : p.critics;
  if (traversable * 20 < n) {  // under 5 %
    std::ostringstream m;
    m << (traversable == 0 ? std::string("no surfel is traversable")
                           : "only " + pct(static_cast<double>(traversable) / n) + " of the surfels are traversable");
    const char* names[kReasons] = {"tilt", "roughness", "height difference", "ground clearance", "headroom"};
    const double height = trav ? trav->robot().height_m : p.min_headroom_m;
    const std::string keys[kReasons] = {"robot.critics.tilt_deg.max = " + num(c.tilt_deg.max, 1) + " deg",
                                        "robot.critics.roughness_m.max = " + num(c.roughness_m.max, 3) + " m",
                                        "robot.critics.height_diff_m.max = " + num(c.height_diff_m.max, 2) + " m",
                                        "robot.critics.clearance_m.max = " + num(c.clearance_m.max, 2) + " m",
                                        "robot.height_m = " + num(height, 2) + " m"};
    std::string why;
    for (int b = 0; b < kReasons; ++b)
      if (fails[b] * 10 >= n)
        why += (why.empty() ? "" : ", ") + pct(static_cast<double>(fails[b]) / n) + " fail " + names[b] + " (" +
               keys[b] + ")";
    if (!why.empty())
      m << ": " << why << "; relax those ranges in a --config file only if the robot can take such ground";
    else if (too_few * 2 > n)
      m << ": most surfels have too few points (see above)";
    w.push_back(m.str());
  }
  return w;
}

void printWarnings(const char* /*tool*/, const std::vector<std::string>& warnings) {
  for (const std::string& s : warnings) std::cerr << "warning: " << s << "\n";
}

}  // namespace surfel_nav::tools
