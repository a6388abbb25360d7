// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace surfel_nav::detail {

/// Writes `path` through `write` into a temporary file beside it, then renames it over `path`: a failed
/// write leaves an existing file untouched. @throws IoError naming the path and the reason.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write, bool binary = true);

/// Lower-case extension of `path` without the dot ("pcd", "ply", ...), empty when there is none.
std::string extensionOf(const std::string& path);

}  // namespace surfel_nav::detail
