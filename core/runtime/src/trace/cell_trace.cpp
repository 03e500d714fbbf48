// SPDX-License-Identifier: Apache-2.0
// Trace ring events and LTTng tracepoints of a cell.
#include "trace/cell_trace.hpp"

#include <bit>
#include <cstring>

#include "cellnet/ipc/message.hpp"

#include "cellnet/base/overloaded.hpp"
#include "trace/lttng_trace.hpp"

namespace cellnet::runtime::detail {

void CellTrace::write(TraceKind kind, std::uint32_t subject, std::initializer_list<std::uint64_t> values) noexcept {
  if (ring_ == nullptr) return;
  ipc::TraceEvent event;
  event.time_ns = ipc::monotonic_ns();
  event.kind = static_cast<std::uint32_t>(kind);
  event.subject = subject;
  std::size_t i = 0;
  for (auto v : values) event.values[i++] = v;
  ring_->write(event);
}

void CellTrace::sample(std::uint32_t id, std::uint64_t time_ns, std::uint64_t device, std::span<const double> values) noexcept {
  if (ring_ == nullptr) return;
  for (std::size_t first = SAMPLE_EVENT_VALUES; first < values.size(); first += SAMPLE_MORE_VALUES) {
    ipc::TraceEvent more;
    more.time_ns = time_ns;
    more.kind = static_cast<std::uint32_t>(TraceKind::SAMPLE_VALUES);
    more.subject = id;
    more.values[0] = first;
    for (std::size_t i = 0; i < SAMPLE_MORE_VALUES && first + i < values.size(); ++i) {
      more.values[1 + i] = std::bit_cast<std::uint64_t>(values[first + i]);
    }
    ring_->write(more);
  }
  ipc::TraceEvent event;
  event.time_ns = time_ns;
  event.kind = static_cast<std::uint32_t>(TraceKind::SAMPLE);
  event.subject = id;
  event.values[0] = device;
  event.values[1] = values.size();
  for (std::size_t i = 0; i < SAMPLE_EVENT_VALUES && i < values.size(); ++i) {
    event.values[2 + i] = std::bit_cast<std::uint64_t>(values[i]);
  }
  ring_->write(event);
}

void CellTrace::status(const engine::StatusEvent& e, std::string_view message) noexcept {
  // Its message first, in STATUS_TEXT events of its seq (a tracer puts them together and names them in the STATUS
  // event that follows), then the STATUS event.
  if (ring_ != nullptr) {
    message = ipc::status_message_prefix(message);
    for (std::size_t offset = 0; offset < message.size(); offset += STATUS_TEXT_BYTES) {
      ipc::TraceEvent event;
      event.time_ns = ipc::monotonic_ns();
      event.kind = static_cast<std::uint32_t>(TraceKind::STATUS_TEXT);
      event.subject = static_cast<std::uint32_t>(offset);
      event.values[0] = e.command_seq;
      const std::string_view part = message.substr(offset, STATUS_TEXT_BYTES);
      std::memcpy(&event.values[1], part.data(), part.size());
      ring_->write(event);
    }
  }
  write(TraceKind::STATUS, e.place, {e.command_seq, e.status == engine::CommandStatus::DONE ? 1U : 2U});
}

void CellTrace::record(const engine::EngineEvent& event, const net::CompiledNet& net,
                       std::span<const std::size_t> device_of_action, std::string_view status_message) {
  std::visit(base::Overloaded{
                 [&](const engine::FiringEvent& e) {
                   write(TraceKind::FIRE, e.transition, {e.seq});
                   lttng_fire(cell_, net.transition_ids[e.transition], e.seq);
                 },
                 [&](const engine::CommandEvent& e) {
                   const auto& action = net.actions[e.action];
                   write(TraceKind::COMMAND, e.place, {e.command_seq, device_of_action[e.action]});
                   lttng_command(cell_, net.place_ids[e.place], action.device, action.command, e.command_seq);
                 },
                 [&](const engine::StatusEvent& e) {
                   status(e, status_message);
                   lttng_status(cell_, net.place_ids[e.place], e.command_seq, e.status == engine::CommandStatus::DONE);
                 },
                 [&](const engine::SignalEvent& e) { write(TraceKind::SIGNAL, e.signal, {e.value ? 1U : 0U}); },
                 [&](const engine::AlarmEvent& e) { write(TraceKind::ALARM, e.signal, {e.place}); },
                 [&](const engine::HoldEvent& e) { write(TraceKind::HOLD, e.transition, {e.held ? 1U : 0U}); },
                 [&](const engine::ForceEvent& e) {
                   write(TraceKind::FORCE, e.signal, {e.forced ? 1U : 0U, e.value ? 1U : 0U});
                 },
             },
             event);
}

}  // namespace cellnet::runtime::detail
