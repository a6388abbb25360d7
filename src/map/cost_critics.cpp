// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "surfel_nav/map/cost_critics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/parameters.hpp"

namespace surfel_nav {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

/// A critic range: both ends within the table's bounds (finite, >= 0), min <= max.
void checkRange(const char* key, const CriticRange& r) {
  const ParameterInfo& info = parameterInfo(key);
  const bool bounded = std::isfinite(r.min) && std::isfinite(r.max) && r.min >= info.min && r.max <= info.max;
  std::ostringstream m;
  if (!bounded)
    m << "critic range '" << key << "' must be " << info.accepted() << ", got [" << r.min << ", " << r.max << "]";
  else if (r.min > r.max)
    m << "critic range '" << key << "' has min " << r.min << " > max " << r.max;
  else
    return;
  throw ParameterError(m.str());
}

/// Critic normalised by its range to [0, 1].
double normalised(double v, const CriticRange& r) {
  const double width = r.max - r.min;
  if (!(width > 0.0)) return 0.0;
  return std::clamp((v - r.min) / width, 0.0, 1.0);
}

bool outside(double v, const CriticRange& r) { return !(v >= r.min && v <= r.max); }

}  // namespace

CostCritics::CostCritics(const CriticParams& p) : params_(p) {
  // Ranges and messages: the parameter table (surfel_nav/map/parameters.hpp).
  checkRange("robot.critics.tilt_deg", p.tilt_deg);
  checkRange("robot.critics.roughness_m", p.roughness_m);
  checkRange("robot.critics.height_diff_m", p.height_diff_m);
  checkRange("robot.critics.clearance_m", p.clearance_m);
  parameterInfo("robot.critics.w_tilt").check(p.w_tilt);
  parameterInfo("robot.critics.w_roughness").check(p.w_roughness);
  parameterInfo("robot.critics.w_height_diff").check(p.w_height_diff);
  parameterInfo("robot.critics.w_clearance").check(p.w_clearance);
  if (p.w_tilt + p.w_roughness + p.w_height_diff + p.w_clearance <= 0.0)
    throw ParameterError(
        "critic weights are all zero: at least one of w_tilt, w_roughness, w_height_diff, "
        "w_clearance must be > 0");
  parameterInfo("robot.critics.max_cost").check(p.max_cost);
}

double CostCritics::tiltDeg(const Eigen::Vector3f& n) {
  // eq. 2: t_s = max(|atan2(n_x, n_z)|, |atan2(n_y, n_z)|), roll and pitch of the surfel. For n_z >= 0 (every
  // oriented normal) |atan2(a, n_z)| = atan2(|a|, n_z) grows with |a|: one atan2 of the larger component (the
  // same values: 0 of 50 M random normals differed, near-flat ones and ties among them).
  const double nx = n.x(), ny = n.y(), nz = n.z();
  if (nz >= 0.0) return kRadToDeg * std::atan2(std::max(std::abs(nx), std::abs(ny)), nz);
  return kRadToDeg * std::max(std::abs(std::atan2(nx, nz)), std::abs(std::atan2(ny, nz)));
}

CriticValues CostCritics::measure(const Eigen::Vector3f& normal, float d, const float* x, const float* y,
                                  const float* z, std::size_t n, HeightDiff height_diff, float z_quantum,
                                  float* lowest_distance) {
  CriticValues c;
  c.tilt_deg = tiltDeg(normal);
  if (n == 0) return c;
  const float inv_len = 1.f / normal.norm();  // eqs. 3 and 5 divide by sqrt(A^2 + B^2 + C^2)
  const float nx = normal.x() * inv_len, ny = normal.y() * inv_len, nz = normal.z() * inv_len, dd = d * inv_len;
  float sum_abs = 0.f, max_above = -std::numeric_limits<float>::infinity();
  float min_below = std::numeric_limits<float>::infinity();
  // A quantised height is anywhere within half a step of the true one: that much of each distance is the
  // grid's, not the ground's.
  const float half_q = 0.5f * z_quantum;
  float zmin = z[0], zmax = z[0];
#pragma omp simd reduction(+ : sum_abs) reduction(max : max_above, zmax) reduction(min : zmin, min_below)
  for (std::size_t i = 0; i < n; ++i) {
    const float dist = nx * x[i] + ny * y[i] + nz * z[i] + dd;
    // Ternaries, not std::min / std::max: their reference results keep GCC 12 from vectorising the loop.
    const float beyond = std::abs(dist) - half_q;
    sum_abs += beyond > 0.f ? beyond : 0.f;
    max_above = dist > max_above ? dist : max_above;
    min_below = dist < min_below ? dist : min_below;
    zmin = z[i] < zmin ? z[i] : zmin;
    zmax = z[i] > zmax ? z[i] : zmax;
  }
  if (lowest_distance) *lowest_distance = min_below * normal.norm();      // in the units of the caller's plane
  c.roughness_m = static_cast<double>(sum_abs) / static_cast<double>(n);  // eq. 3: mean |point-to-plane distance|
  // eq. 4 measures max z - min z, which on a plain slope is 2 r_s tan(tilt): the tilt counted twice. The step
  // across the fitted plane means the same at any r_s and on any slope.
  c.height_diff_m = std::max(0.0, (height_diff == HeightDiff::ZRange ? static_cast<double>(zmax) - zmin
                                                                     : static_cast<double>(max_above) - min_below) -
                                      2.0 * half_q);
  c.clearance_m = std::max(0.0, static_cast<double>(max_above) - half_q);  // eq. 5: farthest point above the plane
  return c;
}

std::uint8_t CostCritics::failedCritics(const CriticValues& c) const {
  std::uint8_t f = 0;
  if (outside(c.tilt_deg, params_.tilt_deg)) f |= kTiltFailed;
  if (outside(c.roughness_m, params_.roughness_m)) f |= kRoughnessFailed;
  if (outside(c.height_diff_m, params_.height_diff_m)) f |= kHeightDiffFailed;
  if (outside(c.clearance_m, params_.clearance_m)) f |= kClearanceFailed;
  return f;
}

double CostCritics::cost(const CriticValues& c) const {
  const CriticParams& p = params_;
  if (failedCritics(c) != 0) return p.max_cost;
  // eq. 6 on range-normalised critics, scaled to [0, M].
  const double wsum = p.w_tilt + p.w_roughness + p.w_height_diff + p.w_clearance;
  const double j = p.w_tilt * normalised(c.tilt_deg, p.tilt_deg) +
                   p.w_roughness * normalised(c.roughness_m, p.roughness_m) +
                   p.w_height_diff * normalised(c.height_diff_m, p.height_diff_m) +
                   p.w_clearance * normalised(c.clearance_m, p.clearance_m);
  return p.max_cost * j / wsum;
}

std::string CostCritics::describe(std::uint8_t flags) {
  std::string s;
  auto add = [&](std::uint8_t bit, const char* name) {
    if (flags & bit) s += (s.empty() ? "" : ", ") + std::string(name);
  };
  add(kTiltFailed, "tilt");
  add(kRoughnessFailed, "roughness");
  add(kHeightDiffFailed, "height difference");
  add(kClearanceFailed, "ground clearance");
  add(kTooFewPoints, "too few points");
  add(kNoHeadroom, "no headroom");
  return s;
}

}  // namespace surfel_nav
