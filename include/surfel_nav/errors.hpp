// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <stdexcept>
#include <string>
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief Base of every exception surfel_nav throws; `what()` is a one-line, specific reason.
class SURFEL_NAV_CORE_EXPORT Error : public std::runtime_error {
public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// @brief A parameter is out of its documented domain (e.g. `d_s <= 0`, a range with min > max).
class SURFEL_NAV_CORE_EXPORT ParameterError : public Error {
public:
  explicit ParameterError(const std::string& what) : Error(what) {}
};

/// @brief The input cloud cannot give a map (empty, no finite point, too few points, degenerate, too large).
class SURFEL_NAV_CORE_EXPORT CloudError : public Error {
public:
  explicit CloudError(const std::string& what) : Error(what) {}
};

/// @brief A file could not be read or written, or is malformed or truncated.
class SURFEL_NAV_CORE_EXPORT IoError : public Error {
public:
  explicit IoError(const std::string& what) : Error(what) {}
};

/// @brief A planning query is impossible as posed: a start or goal with no traversable surface within the snap
/// tolerance, or one whose snapped state is invalid (an unknown planner name is a ParameterError).
class SURFEL_NAV_CORE_EXPORT PlanningError : public Error {
public:
  explicit PlanningError(const std::string& what) : Error(what) {}
};

}  // namespace surfel_nav
