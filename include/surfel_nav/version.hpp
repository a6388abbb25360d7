// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#define SURFEL_NAV_VERSION_MAJOR 0
#define SURFEL_NAV_VERSION_MINOR 1
#define SURFEL_NAV_VERSION_PATCH 0
#define SURFEL_NAV_VERSION_STRING "0.1.0"
