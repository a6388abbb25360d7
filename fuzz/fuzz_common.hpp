// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
// Shared by the libFuzzer targets: the rule they all check (a bad input is a surfel_nav::Error with a
// message, never a crash, a hang, a leak or any other exception), and a per-process scratch file for the
// entry points that read or write files.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>

#include "surfel_nav/errors.hpp"

namespace surfel_nav::fuzz {

/// Aborts (libFuzzer reports a crash and saves the input) with `why`.
[[noreturn]] inline void fail(const std::string& why) {
  std::fprintf(stderr, "surfel_nav fuzz invariant broken: %s\n", why.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Runs `body`; a surfel_nav::Error must carry a non-empty one-line message, anything else thrown is a bug.
/// Returns true when `body` completed without an exception.
template <class F>
bool expectOnlyErrors(const char* what, F&& body) {
  try {
    body();
    return true;
  } catch (const surfel_nav::Error& e) {
    const std::string msg = e.what();
    if (msg.empty()) fail(std::string(what) + ": surfel_nav::Error with an empty message");
    if (msg.find('\n') != std::string::npos) fail(std::string(what) + ": multi-line message: " + msg);
    return false;
  } catch (const std::exception& e) {
    fail(std::string(what) + ": exception that is not a surfel_nav::Error: " + e.what());
  } catch (...) {
    fail(std::string(what) + ": non-std exception");
  }
}

/// A file name private to this process (fuzzers may run in parallel jobs), with the given suffix.
inline std::string scratchPath(const std::string& suffix) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/surfel_nav_fuzz_" + std::to_string(::getpid()) + suffix;
}

inline void writeBytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) fail("cannot write the scratch file " + path);
}

inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace surfel_nav::fuzz
