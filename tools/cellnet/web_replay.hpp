// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet web --replay RECORD`: the live page over a record of `cellnet trace --record`. The page gets the
// record's net and every event in its snapshot and plays them itself (time slider, play/pause, speed); the
// server only serves them and refuses every operator action (a record has no cell to act on).

#include <string>

#include "trace_record.hpp"

namespace cellnet::cli {

/// One record, served to the page.
/// @note Not thread-safe: the web server's one thread calls everything; nothing blocks after load().
class WebReplay {
 public:
  /// Reads the record at `path`; false with `error` as FILE:LINE:COL: message when it is not one.
  bool load(const std::string& path, std::string& error);
  /// The page's first frame: {"type": "snapshot", "mode": "replay", "net", "marked" (at the record's start),
  /// "record": {"file", "events", "lost", "ended", "end_reason", "from_start"}, ...} (the live snapshot's
  /// keys).
  [[nodiscard]] std::string snapshot() const;
  /// The answer to a page's message: a refusal `replay` for every action.
  [[nodiscard]] std::string answer(const std::string& message) const;
  /// The name of the cell the record was made of.
  [[nodiscard]] std::string cell() const;
  /// Events in the record.
  [[nodiscard]] std::size_t events() const { return record_.events.size(); }

 private:
  std::string file_;
  Record record_;
};

}  // namespace cellnet::cli
