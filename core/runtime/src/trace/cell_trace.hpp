// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cell's trace: events in the segment's trace ring (what `cellnet trace` reads) and LTTng tracepoints.

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

#include "cellnet/engine/engine.hpp"
#include "cellnet/ipc/layout.hpp"
#include "cellnet/runtime/trace_events.hpp"

namespace cellnet::runtime::detail {

/// Writes the cell's trace events; a trace without a ring (RunOptions::trace_ring off) writes none.
/// @note The engine thread only: it is the trace ring's one writer.
class CellTrace {
 public:
  /// Traces into `ring` (nullptr: no ring events) for cell `cell` (LTTng names it).
  CellTrace(ipc::CellTraceRing* ring, std::string cell) : ring_(ring), cell_(std::move(cell)) {}
  /// One event of `kind` about `subject` with up to five values, stamped now.
  void write(TraceKind kind, std::uint32_t subject, std::initializer_list<std::uint64_t> values) noexcept;
  /// A device's sample `id` taken at `time_ns` by `device`: its value count and values (past the
  /// first three in SAMPLE_VALUES events before the SAMPLE event, so a tracer puts them together).
  void sample(std::uint32_t id, std::uint64_t time_ns, std::uint64_t device, std::span<const double> values) noexcept;
  /// An event of the engine's outbox, in `net`'s terms (`device_of_action`: each action's device index); a status
  /// event carries what its device said, `status_message`.
  void record(const engine::EngineEvent& event, const net::CompiledNet& net, std::span<const std::size_t> device_of_action,
              std::string_view status_message = {});

 private:
  void status(const engine::StatusEvent& e, std::string_view message) noexcept;

  ipc::CellTraceRing* ring_;
  std::string cell_;
};

}  // namespace cellnet::runtime::detail
