// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file Output files: the output directory, text and JSON written through a temporary file.

#include <nlohmann/json.hpp>

#include <string>

namespace surfel_nav::tools {

/// Creates `dir` (and its parents) if needed. @throws UsageError when it cannot, or when it is a file.
void ensureDirectory(const std::string& dir);

/// `dir` + "/" + `name`.
std::string joinPath(const std::string& dir, const std::string& name);

/// Writes `text` to `path` through `path.tmp` and a rename. @throws surfel_nav::IoError.
void writeTextFile(const std::string& path, const std::string& text);

/// Writes pretty-printed JSON (2-space indent, trailing newline).
void writeJson(const std::string& path, const nlohmann::ordered_json& j);

/// Removes `path` if it exists (stale outputs of an earlier run); ignores errors.
void removeIfExists(const std::string& path);

/// A double rounded to `decimals` places, for JSON that reads well.
double rounded(double v, int decimals);

}  // namespace surfel_nav::tools
