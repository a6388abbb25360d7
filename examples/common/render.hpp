// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file The tools' pictures: a top-down view of the surfel costs (lowest surface, and the upper surfaces
/// where layers overlap), colour bar, scale bar and axes in metres; optionally a path with its start and goal
/// and an elevation profile along it.

#include <Eigen/Core>
#include <surfel_nav/map/surfel_map.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "image.hpp"

namespace surfel_nav::tools {

/// Colour of a cost, as SurfelMap::costColor (the paper's RGB encoding; red for non-traversable).
Rgb costRgb(double cost, double max_cost, bool traversable);

/// @brief What is drawn for each surfel: its cost and traversability (the map's own, or re-judged for one
/// robot), shown in the colours of SurfelMap::costColor, quantised to 64 steps of cost.
struct MapLook {
  std::function<double(std::uint32_t)> cost;
  std::function<bool(std::uint32_t)> traversable;
  /// CriticFlag bits of each surfel (optional): ceilings (kNoHeadroom) get a colour of their own.
  std::function<std::uint8_t(std::uint32_t)> failed;
  double max_cost = 255.0;
  std::string title;
  int max_panel_px = 900;  ///< the longer side of a panel, in pixels
};

/// @brief A path drawn on the map (plan.png).
struct PathOverlay {
  std::vector<Eigen::Vector4d> states;  ///< x, y, z, yaw; empty when nothing was found
  std::vector<double> costs;            ///< surfel cost at each state
  std::vector<bool> traversable;        ///< whether each state is on traversable ground
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), goal = Eigen::Vector3d::Zero();
};

/// @brief map.png (overlay null) or plan.png (with the path, its ends and an elevation profile).
Image renderMap(const SurfelMap& map, const MapLook& look, const PathOverlay* overlay = nullptr);

}  // namespace surfel_nav::tools
