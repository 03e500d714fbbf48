// SPDX-License-Identifier: Apache-2.0
#pragma once
// Progress of a long job on stderr, the way `analyze` shows it: only on a terminal, never with --quiet.

#include <chrono>
#include <string>

namespace cellnet::cli {

/// Writes progress lines to stderr while a job runs: a phase's first line at once, then at most one line every
/// two seconds. Silent when `quiet`, and when stderr is not a terminal (a script or a log file reads it) unless
/// `always` (`--progress`).
/// @note One thread; writes to std::cerr.
class ProgressLine {
 public:
  /// `label` starts every line ("analyze").
  ProgressLine(std::string label, bool quiet, bool always = false);
  /// True when lines are written at all.
  [[nodiscard]] bool shown() const { return shown_; }
  /// A line now: a phase begins.
  void begin(const std::string& text);
  /// A line if the last one is two seconds old.
  void tick(const std::string& text);
  /// Seconds since the job began.
  [[nodiscard]] double seconds() const;

 private:
  void write(const std::string& text);

  std::string label_;
  bool shown_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace cellnet::cli
