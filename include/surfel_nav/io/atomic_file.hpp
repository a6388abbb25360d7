// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include "surfel_nav/map/export.hpp"

namespace surfel_nav {

/// @brief Writes `path` through `write` (binary stream) into a temporary file beside it, then renames it
/// over `path`: a failed write leaves an existing file untouched and no temporary behind.
/// @throws IoError naming the path and the reason; exceptions thrown by `write` propagate.
SURFEL_NAV_CORE_EXPORT void writeFileAtomically(const std::string& path,
                                                const std::function<void(std::ostream&)>& write);

}  // namespace surfel_nav
