// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file Umbrella header: the whole public API of surfel_nav.

#include "surfel_nav/errors.hpp"
#include "surfel_nav/io/atomic_file.hpp"
#include "surfel_nav/io/cloud_io.hpp"
#include "surfel_nav/io/map_io.hpp"
#include "surfel_nav/map/cost_critics.hpp"
#include "surfel_nav/map/parameters.hpp"
#include "surfel_nav/map/preprocess.hpp"
#include "surfel_nav/map/surfel.hpp"
#include "surfel_nav/map/surfel_map.hpp"
#include "surfel_nav/map/surfel_map_params.hpp"
#include "surfel_nav/ompl/elevation_state_space.hpp"
#include "surfel_nav/ompl/planning.hpp"
#include "surfel_nav/map/robot_model.hpp"
#include "surfel_nav/ompl/surfel_cost_objective.hpp"
#include "surfel_nav/ompl/surfel_samplers.hpp"
#include "surfel_nav/ompl/surfel_validity.hpp"
#include "surfel_nav/map/traversability.hpp"
#include "surfel_nav/pcl/from_pcl.hpp"
#include "surfel_nav/scenes/scenes.hpp"
#include "surfel_nav/version.hpp"
