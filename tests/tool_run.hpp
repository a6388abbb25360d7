// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// Running the command-line tools from the tests as a user runs them: no shell interpretation of the
// arguments; stdout, stderr and the exit status captured.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace surfel_nav::test {

struct ToolRun {
  int code = -1;
  std::string out, err;
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `tool` with `args`; its stdout and stderr go to `log`.out and `log`.err, which are kept.
inline ToolRun runTool(const std::string& tool, const std::vector<std::string>& args,
                       const std::filesystem::path& log) {
  std::string cmd = shellQuote(tool);
  for (const auto& a : args) cmd += " " + shellQuote(a);
  const std::string out = log.string() + ".out", err = log.string() + ".err";
  cmd += " >" + shellQuote(out) + " 2>" + shellQuote(err) + " </dev/null";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = readFile(out);
  r.err = readFile(err);
  return r;
}

inline std::string describe(const ToolRun& r) {
  return "exit " + std::to_string(r.code) + "\nstdout: " + r.out + "\nstderr: " + r.err;
}

}  // namespace surfel_nav::test
