// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace surfel_nav::tools {

bool stderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

PhaseDisplay::PhaseDisplay(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {
  phase_start_ = start_;
  if (enabled) thread_ = std::thread([this] { loop(); });
}

PhaseDisplay::~PhaseDisplay() {
  finish();
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void PhaseDisplay::enable(bool on) {
  enabled_ = on;
  if (on && !thread_.joinable()) thread_ = std::thread([this] { loop(); });
}

void PhaseDisplay::phase(const std::string& name, double fraction) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!phase_.empty()) draw(true);
  phase_ = name;
  fraction_ = fraction;
  phase_start_ = std::chrono::steady_clock::now();
  draw(false);
}

void PhaseDisplay::fraction(double f) {
  std::lock_guard<std::mutex> lock(mutex_);
  fraction_ = f;
}

void PhaseDisplay::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!phase_.empty()) draw(true);
  phase_.clear();
}

void PhaseDisplay::draw(bool final_line) {
  if (!enabled_ || phase_.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  const double t = std::chrono::duration<double>(now - phase_start_).count();
  if (final_line) {
    std::fprintf(stderr, "\r\033[K%-13s done  %6.1f s\n", phase_.c_str(), t);
  } else if (fraction_ >= 0.0) {  // a bar of the fraction done
    const double done = std::min(fraction_, 1.0);
    const int filled = static_cast<int>(done * 20.0);
    std::fprintf(stderr, "\r\033[K%-13s [%.*s%*s] %3d%% %6.1f s", phase_.c_str(), filled, "####################",
                 20 - filled, "", static_cast<int>(std::lround(100.0 * done)), t);
  } else {  // a bouncing block: no fraction known (reading, writing)
    static const char* frames[] = {"[=     ]", "[ =    ]", "[  =   ]", "[   =  ]", "[    = ]",
                                   "[     =]", "[    = ]", "[   =  ]", "[  =   ]", "[ =    ]"};
    const int f = static_cast<int>(t * 8.0) % 10;
    std::fprintf(stderr, "\r\033[K%-13s %s %6.1f s", phase_.c_str(), frames[f], t);
  }
  std::fflush(stderr);
}

void PhaseDisplay::loop() {
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(125));
    std::lock_guard<std::mutex> lock(mutex_);
    draw(false);
  }
}

}  // namespace surfel_nav::tools
