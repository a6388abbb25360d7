// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// Synthetic clouds with analytic answers, and the tests' one error-expectation check (expectThrowsWith).

#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "surfel_nav/errors.hpp"
#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/map/traversability.hpp"
#include "surfel_nav/scenes/scenes.hpp"

namespace surfel_nav::test {

/// The map of built-in scene `name` (default parameters), built once per test process and shared.
inline std::shared_ptr<const SurfelMap> sceneMap(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const SurfelMap>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& m = cache[name];
  if (!m) m = std::make_shared<const SurfelMap>(SurfelMap::build(makeScene(name).points));
  return m;
}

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
  return heightField(
      -half, half, -half, half, spacing, [](double, double) { return 0.0; }, sigma);
}

/// The surfel nearest to (x, y) on the layer whose surface is at height z_surface there.
inline const Surfel& surfelAt(const SurfelMap& map, double x, double y, double z_surface) {
  const auto sp = map.surfaceNear(Eigen::Vector3d(x, y, z_surface + map.params().elevation_m), 0.5);
  if (!sp) throw std::runtime_error("no surfel near the query");
  return map.surfel(sp.surfel);
}

constexpr double kPi = 3.14159265358979323846;
/// The map seen by the robot it was built for: the judgement stored in Surfel::failed / cost.
inline Traversability buildTimeView(const SurfelMap& map) {
  return Traversability(std::make_shared<const SurfelMap>(map), RobotModel::fromMapParams(map.params()));
}

/// @brief The one "this call throws this error" check of the tests: runs `f()`, which must throw an E (or a
/// subclass of E) whose message is one non-empty line containing every string of `needles`.
///
/// No exception, another surfel_nav::Error subclass, an exception that is no surfel_nav::Error, a multi-line or
/// empty message, or a missing needle each add a (non-fatal) failure naming `what`.
/// @return the message caught ("" if no E was caught), for checks of its own (e.g. how it begins).
template <class E, class F>
std::string expectThrowsWith(const std::string& what, F&& f, const std::vector<std::string>& needles = {}) {
  static_assert(std::is_base_of_v<Error, E> && !std::is_same_v<Error, E>,
                "E is the exact surfel_nav::Error subclass the call documents");
  SCOPED_TRACE(what);
  try {
    std::forward<F>(f)();
  } catch (const E& e) {
    const std::string msg = e.what();
    EXPECT_FALSE(msg.empty()) << what << ": empty message";
    EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": multi-line message: " << msg;
    for (const std::string& n : needles)
      EXPECT_NE(msg.find(n), std::string::npos) << what << ": '" << n << "' not in: " << msg;
    return msg;
  } catch (const Error& e) {
    ADD_FAILURE() << what << ": wrong surfel_nav::Error subclass: " << e.what();
    return {};
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not a surfel_nav::Error: " << e.what();
    return {};
  } catch (...) {
    ADD_FAILURE() << what << ": an exception that is no std::exception";
    return {};
  }
  ADD_FAILURE() << what << ": no exception";
  return {};
}

inline double deg(double rad) { return rad * 180.0 / kPi; }
inline double rad(double deg) { return deg * kPi / 180.0; }

}  // namespace surfel_nav::test
