#pragma once
/// \file A progress line on stderr for a long single run, as montecarlo draws for its batch:
/// "ehsctl run: [#####     ] t = 12.3 of 40 s, ETA 3 s". Shown only on a terminal.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include <fmt/core.h>

namespace ehsctl {

class ProgressLine {
 public:
  explicit ProgressLine(std::string command)
      : command_(std::move(command)), start_(std::chrono::steady_clock::now()) {}

  /// Draws the line for simulated time t of `duration` [s]; a newline once t reaches it.
  void operator()(double t, double duration) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double frac = duration > 0.0 ? std::min(1.0, std::max(0.0, t / duration)) : 1.0;
    // The first half second draws nothing: a short run stays quiet.
    if (el < 0.5 && frac < 1.0) return;
    if (el < 0.5 && !drawn_) return;
    const int width = 30;
    const auto fill = static_cast<std::size_t>(width * frac);
    const double eta = frac > 0.0 ? el * (1.0 - frac) / frac : 0.0;
    fmt::print(stderr, "\rehsctl {}: [{:<{}}] t = {:.4g} of {:.4g} s, ETA {:.0f} s   ", command_,
               std::string(fill, '#'), width, t, duration, eta);
    drawn_ = true;
    if (frac >= 1.0) fmt::print(stderr, "\n");
  }

 private:
  std::string command_;
  std::chrono::steady_clock::time_point start_;
  bool drawn_ = false;
};

}  // namespace ehsctl
