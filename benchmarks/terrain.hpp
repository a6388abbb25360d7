// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

// Deterministic synthetic terrain shared by the benchmarks: smooth rolling hills with an analytic normal,
// sampled on a regular 0.1 m grid, with Gaussian noise in z.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace surfel_nav {
namespace bench {

/// Grid spacing of makeTerrain() [m]: n points cover a square of side sqrt(n) * kTerrainSpacing.
constexpr double kTerrainSpacing = 0.1;
/// Standard deviation of the z noise of makeTerrain() [m].
constexpr double kTerrainNoiseSigma = 0.02;

namespace detail {

constexpr double kTwoPi = 6.283185307179586476925;

/// One sinusoidal hill component a * sin(k (u . (x, y)) + phase), with k = 2 pi / wavelength.
struct Wave {
  double amplitude;   ///< [m]
  double wavelength;  ///< [m]
  double ux, uy;      ///< Direction of travel (unit).
  double phase;       ///< [rad]
};

/// The hills. Amplitudes sum to 2.9 m. Each wave's slope is at most a k along its direction, so the steepest
/// possible slope is |(0.118, 0) + (0, 0.105) + (0.071, 0.071)| = 0.258, i.e. 14.5 degrees.
inline const Wave* waves(std::size_t* count) {
  static const Wave kWaves[] = {
      {1.5, 80.0, 1.0, 0.0, 0.3},
      {1.0, 60.0, 0.0, 1.0, 1.1},
      {0.4, 25.0, 0.7071067811865476, 0.7071067811865476, 2.0},
  };
  *count = sizeof(kWaves) / sizeof(kWaves[0]);
  return kWaves;
}

/// Uniform double in [0, 1) from the top 53 bits of one draw (the same on every platform).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Box-Muller: two independent standard normal deviates from two uniform draws (std::normal_distribution is
/// implementation-defined, this is not).
inline void boxMuller(std::mt19937_64& rng, double* z0, double* z1) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: log(u1) is finite
  const double u2 = uniform01(rng);
  const double r = std::sqrt(-2.0 * std::log(u1));
  *z0 = r * std::cos(kTwoPi * u2);
  *z1 = r * std::sin(kTwoPi * u2);
}

}  // namespace detail

/// Height h(x, y) of the noise-free terrain [m].
inline double terrainHeight(double x, double y) {
  std::size_t n = 0;
  const detail::Wave* w = detail::waves(&n);
  double h = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double k = detail::kTwoPi / w[i].wavelength;
    h += w[i].amplitude * std::sin(k * (w[i].ux * x + w[i].uy * y) + w[i].phase);
  }
  return h;
}

/// Gradient (dh/dx, dh/dy) of terrainHeight().
inline Eigen::Vector2d terrainGradient(double x, double y) {
  std::size_t n = 0;
  const detail::Wave* w = detail::waves(&n);
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double k = detail::kTwoPi / w[i].wavelength;
    const double c = w[i].amplitude * k * std::cos(k * (w[i].ux * x + w[i].uy * y) + w[i].phase);
    g += c * Eigen::Vector2d(w[i].ux, w[i].uy);
  }
  return g;
}

/// Analytic unit normal of the noise-free terrain at (x, y), oriented up (n_z > 0).
inline Eigen::Vector3d terrainNormal(double x, double y) {
  const Eigen::Vector2d g = terrainGradient(x, y);
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

/// @brief `n_points` points of the terrain, deterministic for a given seed.
///
/// Points lie on a regular grid of kTerrainSpacing, row by row, `ceil(sqrt(n))` points per row, at cell
/// centres ((i + 0.5) * spacing, so no point sits on a 0.1 m or 0.2 m voxel boundary); z is terrainHeight()
/// plus Gaussian noise of sigma kTerrainNoiseSigma from std::mt19937_64(seed). 1,000,000 points cover
/// 100 m x 100 m.
inline std::vector<Eigen::Vector3d> makeTerrain(std::size_t n_points, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(n_points);
  std::size_t side = static_cast<std::size_t>(std::sqrt(static_cast<double>(n_points)));
  while (side * side < n_points) ++side;
  std::mt19937_64 rng(seed);
  double noise[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < n_points; ++i) {
    if (i % 2 == 0) detail::boxMuller(rng, &noise[0], &noise[1]);
    const double x = (static_cast<double>(i % side) + 0.5) * kTerrainSpacing;
    const double y = (static_cast<double>(i / side) + 0.5) * kTerrainSpacing;
    pts.emplace_back(x, y, terrainHeight(x, y) + kTerrainNoiseSigma * noise[i % 2]);
  }
  return pts;
}

/// @brief The terrain over a square of side `side_m` from the origin, a point every `spacing_m`, at cell centres,
/// with makeTerrain()'s noise: a map large enough for long problems (the hard set's `long` class, at least 400 m
/// x 400 m) at a spacing such maps are kept at.
inline std::vector<Eigen::Vector3d> makeTerrainSquare(double side_m, double spacing_m, std::uint64_t seed) {
  const auto n = static_cast<std::size_t>(std::ceil(side_m / spacing_m));
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(n * n);
  std::mt19937_64 rng(seed);
  double noise[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < n * n; ++i) {
    if (i % 2 == 0) detail::boxMuller(rng, &noise[0], &noise[1]);
    const double x = (static_cast<double>(i % n) + 0.5) * spacing_m;
    const double y = (static_cast<double>(i / n) + 0.5) * spacing_m;
    pts.emplace_back(x, y, terrainHeight(x, y) + kTerrainNoiseSigma * noise[i % 2]);
  }
  return pts;
}

}  // namespace bench
}  // namespace surfel_nav
