// Trace ring events and LTTng tracepoints of a cell.
#include "trace/cell_trace.hpp"

#include <bit>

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
  ipc::TraceEvent event;
  event.time_ns = time_ns;
  event.kind = static_cast<std::uint32_t>(TraceKind::SAMPLE);
  event.subject = id;
  event.values[0] = device;
  event.values[1] = values.size();
  for (std::size_t i = 0; i < 3 && i < values.size(); ++i) event.values[2 + i] = std::bit_cast<std::uint64_t>(values[i]);
  ring_->write(event);
}

void CellTrace::record(const engine::EngineEvent& event, const net::CompiledNet& net,
                       std::span<const std::size_t> device_of_action) {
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
                   const bool done = e.status == engine::CommandStatus::DONE;
                   write(TraceKind::STATUS, e.place, {e.command_seq, done ? 1U : 2U});
                   lttng_status(cell_, net.place_ids[e.place], e.command_seq, done);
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
