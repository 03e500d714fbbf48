// SPDX-License-Identifier: Apache-2.0
#include "progress_line.hpp"

#include <unistd.h>

#include <iostream>
#include <utility>

namespace cellnet::cli {

ProgressLine::ProgressLine(std::string label, bool quiet, bool always)
    : label_(std::move(label)),
      shown_(!quiet && (always || ::isatty(STDERR_FILENO) == 1)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressLine::begin(const std::string& text) {
  if (shown_) write(text);
}

void ProgressLine::tick(const std::string& text) {
  if (!shown_ || std::chrono::steady_clock::now() - last_ < std::chrono::seconds(2)) return;
  write(text);
}

double ProgressLine::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::write(const std::string& text) {
  last_ = std::chrono::steady_clock::now();
  std::cerr << label_ << ": " << text << "\n";
}

}  // namespace cellnet::cli
