// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// Synthetic clouds with analytic answers, shared by the tests.

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "surfel_nav/map/surfel_map.hpp"

namespace surfel_nav::test {

/// Gaussian noise from mt19937_64 via Box-Muller: identical on every standard library.
class Noise {
public:
  explicit Noise(std::uint64_t seed) : rng_(seed) {}
  double operator()(double sigma) {
    if (sigma == 0.0) return 0.0;
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

private:
  std::mt19937_64 rng_;
};

/// Height field z = f(x, y) sampled on a grid over [x0, x1] x [y0, y1], with optional z noise.
inline std::vector<Eigen::Vector3d> heightField(double x0, double x1, double y0, double y1, double spacing,
                                                const std::function<double(double, double)>& f, double sigma = 0.0,
                                                std::uint64_t seed = 7) {
  Noise noise(seed);
  std::vector<Eigen::Vector3d> pts;
  const int nx = static_cast<int>(std::floor((x1 - x0) / spacing + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor((y1 - y0) / spacing + 1e-9)) + 1;
  pts.reserve(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = x0 + i * spacing, y = y0 + j * spacing;
      pts.emplace_back(x, y, f(x, y) + noise(sigma));
    }
  return pts;
}

inline std::vector<Eigen::Vector3d> flatPlane(double half = 5.0, double spacing = 0.05, double sigma = 0.0) {
  return heightField(-half, half, -half, half, spacing, [](double, double) { return 0.0; }, sigma);
}

/// The surfel nearest to (x, y) on the layer whose surface is at height z_surface there.
inline const Surfel& surfelAt(const SurfelMap& map, double x, double y, double z_surface) {
  const auto sp = map.surfaceNear(Eigen::Vector3d(x, y, z_surface + map.params().elevation_m), 0.5);
  if (!sp) throw std::runtime_error("no surfel near the query");
  return map.surfel(sp.surfel);
}

constexpr double kPi = 3.14159265358979323846;
inline double deg(double rad) { return rad * 180.0 / kPi; }
inline double rad(double deg) { return deg * kPi / 180.0; }

}  // namespace surfel_nav::test
