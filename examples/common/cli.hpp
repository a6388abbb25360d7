// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file Conventions shared by the command-line tools: CLI11 set-up (--help, --version, exit-code footer),
/// strict number parsing with one-line errors, and the top-level exception guard.

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace surfel_nav::tools {

/// Exit statuses of the tools (surfel_nav_plan uses all three).
enum ExitCode : int {
  kExitOk = 0,           ///< success; for surfel_nav_plan: an exact solution
  kExitFailure = 1,      ///< bad input or no solution (one line on stderr, "error: ...")
  kExitApproximate = 2,  ///< surfel_nav_plan only: an approximate solution (the path ends short of the goal)
};

/// Bad command-line or configuration input; main() prints "error: <what>" and exits 1.
class UsageError : public std::runtime_error {
public:
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

/// @brief A CLI11 app with the tools' conventions: description, --version, and a footer documenting exit
/// statuses (`exit_codes` lines are appended to the common text).
void configureApp(CLI::App& app, const std::string& description, const std::string& exit_codes);

/// @brief Runs `body` (which parses arguments with CLI11 and does the work), turning every exception into a
/// one-line "error: ..." on stderr and exit status 1. --help and --version exit 0.
int guardedMain(const char* tool, const std::function<int()>& body);

/// @brief Parses argv with CLI11. Negative numbers after the options in `numeric_options` (e.g. `--start
/// -5,0,0`) are joined to their option, so they are not mistaken for flags. Throws CLI::ParseError.
void parseArgs(CLI::App& app, int argc, char** argv, const std::vector<std::string>& numeric_options);

/// @brief Strict parsers: the whole string must be the number; errors name `what` and quote the text.
double parseDouble(const std::string& text, const std::string& what);
double parsePositiveSeconds(const std::string& text, const std::string& what);
std::uint32_t parseSeed(const std::string& text, const std::string& what);
/// "x,y,z" or "x,y,z,yaw" (metres, yaw in radians) -> (x, y, z, yaw); yaw 0 when omitted.
Eigen::Vector4d parsePose(const std::string& text, const std::string& what);

/// Single line: newlines and tabs of a message become "; " and spaces.
std::string oneLine(const std::string& s);

}  // namespace surfel_nav::tools
