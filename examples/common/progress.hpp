// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#pragma once
/// @file Progress on stderr for long work: the current phase and its elapsed time, redrawn in place. Only
/// when enabled (a large cloud and stderr a terminal); silent otherwise.

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

namespace surfel_nav::tools {

/// Whether stderr is a terminal (progress displays are drawn only then).
bool stderrIsTerminal();

class PhaseDisplay {
public:
  explicit PhaseDisplay(bool enabled);
  ~PhaseDisplay();
  PhaseDisplay(const PhaseDisplay&) = delete;
  PhaseDisplay& operator=(const PhaseDisplay&) = delete;

  bool enabled() const { return enabled_; }
  void enable(bool on);
  /// Starts a phase ("reading", "fitting", "writing"); the previous one is closed with its time.
  /// `fraction` < 0: unknown (until fraction() is called).
  void phase(const std::string& name, double fraction = -1.0);
  /// The fraction of the work done, in [0, 1], drawn as a bar (the library's BuildProgress estimate).
  void fraction(double f);
  /// Closes the current phase and clears the line.
  void finish();

private:
  void loop();
  void draw(bool final_line);

  std::atomic<bool> enabled_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::string phase_;
  double fraction_ = -1.0;  ///< < 0: unknown, a bouncing block is drawn instead of a bar
  std::chrono::steady_clock::time_point start_, phase_start_;
  std::thread thread_;
};

}  // namespace surfel_nav::tools
