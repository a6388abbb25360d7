// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <string>

#include "surfel_nav/io/atomic_file.hpp"

namespace surfel_nav::detail {

/// Lower-case extension of `path` without the dot ("pcd", "ply", ...), empty when there is none.
std::string extensionOf(const std::string& path);

}  // namespace surfel_nav::detail
