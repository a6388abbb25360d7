// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// Moved to surfel_nav/map/traversability.hpp in 0.2.0 (the robot's view of a map is part of the map core, which
// needs no OMPL); this header forwards there and will be removed in 0.3.0.
#include "surfel_nav/map/traversability.hpp"
