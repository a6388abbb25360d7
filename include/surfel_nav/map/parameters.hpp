// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// Every parameter of the map build and of the robot described once: its key (as in the tools' YAML files),
// unit, accepted values and meaning. SurfelMapParams::validate, RobotModel::validate and CostCritics check
// against it; the tools read their YAML keys, print --print-config and the README's parameter tables from it.
// A default is never written here: it is the default-constructed struct's.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief What kind of value a parameter holds.
enum class ParameterKind : std::uint8_t {
  Real,     ///< a finite double within [min, max] (open ends when min_open / max_open)
  Integer,  ///< an integer within [min, max]
  Flag,     ///< true or false
  Choice,   ///< one of `choices`
  Range,    ///< a critic range {min, max}: both finite, within [min, max] of the entry, range.min <= range.max
};

/// @brief One parameter, described once.
struct SURFEL_NAV_CORE_EXPORT ParameterInfo {
  std::string key;     ///< "map.sampling_voxel_m": section, then the struct member's name
  std::string symbol;  ///< the paper's symbol ("d_s"), or empty
  std::string unit;    ///< "m", "deg", "s", "bytes", or empty
  ParameterKind kind = ParameterKind::Real;
  double min = -std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< min itself is refused
  double max = std::numeric_limits<double>::infinity();
  bool max_open = false;
  bool length = false;  ///< a length the local frame must hold: at most the largest map extent (100 km)
  std::string choices;  ///< Choice: the accepted names, ", "-separated
  std::string meaning;  ///< what it does (no default: that is the struct's)

  /// The member's name: the key after its last '.' ("sampling_voxel_m").
  std::string name() const;
  /// The accepted values as text: "> 0", ">= 0", "in (0, 1)", ">= 3", "any", "true or false", "ransac or pca".
  std::string accepted() const;
  /// Whether a Real or Integer value is accepted (NaN never is).
  bool accepts(double value) const;
  /// Why `value` is refused: "must be ACCEPTED, got TEXT" (TEXT: `text`, or the value printed); empty when
  /// accepts(value).
  std::string refusal(double value, const std::string& text = {}) const;
  /// @throws ParameterError "parameter 'KEY' (SYMBOL) " + refusal(value) unless accepts(value).
  void check(double value) const;
};

/// @brief The map build's parameters (SurfelMapParams and its PreprocessParams, keys "map.*"), in the order of
/// the YAML file.
SURFEL_NAV_CORE_EXPORT const std::vector<ParameterInfo>& mapParameterTable();
/// @brief The robot's parameters (RobotModel and its CriticParams, keys "robot.*").
SURFEL_NAV_CORE_EXPORT const std::vector<ParameterInfo>& robotParameterTable();
/// @brief The entry of `key` in the map, robot or registered tables. @throws ParameterError for an unknown key.
SURFEL_NAV_CORE_EXPORT const ParameterInfo& parameterInfo(const std::string& key);

}  // namespace surfel_nav
