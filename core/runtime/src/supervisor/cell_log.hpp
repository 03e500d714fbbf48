// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cell's log: lines stamped with the cell clock (and with the controller in a split cell's shared log),
// written by a thread of their own so that no slow or blocked reader of the log ever holds up the engine.

#include <atomic>
#include <cstdint>
#include <memory>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <string_view>

#include "cellnet/net/compiled_net.hpp"
#include "cellnet/runtime/run_options.hpp"
#include "device/device_host.hpp"

namespace spdlog {
class logger;
namespace details {
class thread_pool;
}
}  // namespace spdlog

namespace cellnet::runtime::detail {

/// One cell's logger (spdlog, asynchronous): lines at a level, stamped with the cell clock's time.
/// When the writer falls behind (stdout a pipe nobody reads), the oldest waiting lines are dropped and
/// counted; the cell never waits for its log.
/// @note line() and plain() may be called from any thread; the destructor writes every line still waiting.
class CellLog {
 public:
  /// One line being written: it goes to the log, as one message, when the statement that made it ends.
  class Line {
   public:
    /// A line at `level`; one without stamp always shows.
    Line(const CellLog& log, LogLevel level, bool stamped);
    Line(const Line&) = delete;
    Line& operator=(const Line&) = delete;
    ~Line();
    template <class T>
    Line& operator<<(const T& value) {
      if (shown_) text_ << value;
      return *this;
    }
    Line& operator<<(std::ostream& (*manipulator)(std::ostream&)) {
      if (shown_) text_ << manipulator;
      return *this;
    }

   private:
    const CellLog& log_;
    LogLevel level_;
    bool shown_;
    std::ostringstream text_;
  };

  /// Logs to `out` the lines at `level` and above, stamped by `clock` (which must outlive the log; it may be
  /// assigned a new origin). `label` names the controller in a split cell's part.
  CellLog(std::ostream& out, const CellClock& clock, LogLevel level, std::string label = {});
  CellLog(const CellLog&) = delete;
  CellLog& operator=(const CellLog&) = delete;
  /// Writes every line still waiting (it may block on a reader that does not read), then stops the writer.
  ~CellLog();

  /// Starts a stamped line at `level` (the text's trailing newline, if any, is not doubled).
  [[nodiscard]] Line line(LogLevel level = LogLevel::INFO) const { return Line(*this, level, true); }
  /// Starts a line without stamp that shows at every level (the summary).
  [[nodiscard]] Line plain() const { return Line(*this, LogLevel::INFO, false); }
  /// True when lines at `level` are shown (so a caller can skip building a line nobody sees).
  [[nodiscard]] bool shows(LogLevel level) const { return level >= level_; }
  /// The stamp alone: `   12.345  ` or `   12.345  [arm] `.
  [[nodiscard]] std::string stamp() const;
  /// Blocks until every line submitted so far is written or dropped (a test reading what was logged).
  void wait_written() const;
  /// Lines dropped because the writer was behind.
  [[nodiscard]] std::uint64_t dropped() const;
  [[nodiscard]] const CellClock& clock() const { return clock_; }

 private:
  class CountingSink;
  void submit(LogLevel level, std::string_view text) const;

  const CellClock& clock_;
  LogLevel level_;
  std::string label_;
  mutable std::atomic<std::uint64_t> submitted_{0};
  std::shared_ptr<CountingSink> sink_;
  std::shared_ptr<spdlog::details::thread_pool> writer_;
  std::shared_ptr<spdlog::logger> logger_;
};

/// The marked places of `marking` by name, separated by spaces; `(empty)` for none (the log's way to show
/// one).
inline std::string marked_places_text(const net::CompiledNet& net, std::span<const std::uint32_t> marking) {
  std::string marked;
  for (net::PlaceId p = 0; p < net.place_count(); ++p) {
    if (marking[p] > 0) marked += (marked.empty() ? "" : " ") + net.place_ids[p];
  }
  return marked.empty() ? "(empty)" : marked;
}

}  // namespace cellnet::runtime::detail
