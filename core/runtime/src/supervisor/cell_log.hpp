#pragma once
// The cell's log: lines stamped with the cell clock, and with the controller in a split cell's shared log.

#include <cstdint>
#include <iomanip>
#include <ostream>
#include <span>
#include <sstream>
#include <string>

#include "cellnet/net/compiled_net.hpp"
#include "device/device_host.hpp"

namespace cellnet::runtime::detail {

/// Writes log lines that start with the cell clock's time (and `[CONTROLLER] ` in a split cell's part).
/// @note The engine thread (and the cell's assembly before it).
class CellLog {
 public:
  /// Logs to `out`, stamped by `clock` (which must outlive the log; it may be assigned a new origin).
  CellLog(std::ostream& out, const CellClock& clock, std::string label = {})
      : out_(out), clock_(clock), label_(std::move(label)) {}
  /// Starts a line: writes the stamp and returns the stream to go on with.
  std::ostream& line() const {
    out_ << stamp();
    return out_;
  }
  /// The stamp alone: `   12.345  ` or `   12.345  [arm] `.
  [[nodiscard]] std::string stamp() const {
    std::ostringstream text;  // a stream of its own, so the log's formatting flags stay as they are
    text << std::fixed << std::setprecision(3) << std::setw(9) << clock_.now() << "  ";
    if (!label_.empty()) text << "[" << label_ << "] ";  // the controllers share one log
    return text.str();
  }
  /// The stream, for lines without a stamp (the summary).
  [[nodiscard]] std::ostream& out() const { return out_; }
  [[nodiscard]] const CellClock& clock() const { return clock_; }

 private:
  std::ostream& out_;
  const CellClock& clock_;
  std::string label_;
};

/// The marked places of `marking` by name, separated by spaces; `(empty)` for none (the log's way to show one).
inline std::string marked_places_text(const net::CompiledNet& net, std::span<const std::uint32_t> marking) {
  std::string marked;
  for (net::PlaceId p = 0; p < net.place_count(); ++p) {
    if (marking[p] > 0) marked += (marked.empty() ? "" : " ") + net.place_ids[p];
  }
  return marked.empty() ? "(empty)" : marked;
}

}  // namespace cellnet::runtime::detail
