// SPDX-License-Identifier: Apache-2.0
// Journal and resume of a cell: what the supervisor's write phase records, and what a resume starts from.
#include "supervisor/journal_keeper.hpp"

#include <algorithm>
#include <chrono>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/base/overloaded.hpp"

namespace cellnet::runtime::detail {

std::string JournalKeeper::net_file(bool resume) const {
  if (!resume || config_.journal.empty()) return config_.net;
  const std::string journaled = journal_net_file(config_.journal);
  if (journaled.empty() || journaled == config_.net) return config_.net;
  log_.line() << "resuming net " << journaled << ", the one the journal was written for (reloaded on-line), "
              << "not the configuration's " << config_.net << "\n";
  return journaled;
}

bool JournalKeeper::read_for_resume(const net::CompiledNet& net, bool intact, CellClock& clock) {
  if (config_.journal.empty()) {
    err_ << base::format_compiler_style(
                {{config_.file}, "--resume needs a journal: the cell configuration has no `journal:`"})
         << "\n";
    return false;
  }
  auto read = read_journal(config_.journal, net, intact);
  if (!read.image) {
    err_ << read.error << "\n";
    return false;
  }
  resumed_ = std::move(read.image);
  if (!resumed_->damage.empty()) {
    log_.line(LogLevel::WARN) << "journal damaged: " << resumed_->damage << "; resuming from record "
                              << resumed_->records - 1 << ", the last intact one (--resume-intact)\n";
  }
  // The cell clock goes on from where it was, so that restored timeouts keep their meaning.
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::steady_clock::now().time_since_epoch())
                       .count();
  clock = CellClock(std::min<std::int64_t>(resumed_->clock_origin_ns, now), resumed_->time_scale);
  return true;
}

void JournalKeeper::restore(engine::Engine& engine, const CellClock& clock) const {
  engine::EngineState state = resumed_->engine;
  // A device stops its motion once the supervisor falls silent, so the time without a supervisor is not the
  // device's: a restored command's timeout moves on by it (from the last record, so a little more).
  const double downtime = std::max(0.0, clock.now() - state.now);
  for (auto& timeout : state.timeouts) timeout.at += downtime;
  engine.restore(state);
}

bool JournalKeeper::open(std::shared_ptr<const net::CompiledNet> net, const engine::Engine& engine,
                         const CellClock& clock) {
  if (config_.journal.empty()) return true;
  std::string error;
  writer_ = resumed_ ? JournalWriter::resume(config_.journal, config_.journal_sync, net, *resumed_, error)
                     : JournalWriter::start(config_.journal, config_.journal_sync, net, config_.cell,
                                            clock.origin_ns(), clock.scale(), engine.state(), error);
  if (!writer_) err_ << error << "\n";
  return writer_ != nullptr;
}

void JournalKeeper::restart(std::shared_ptr<const net::CompiledNet> net, const engine::Engine& engine,
                            const CellClock& clock) {
  if (!writer_) return;
  std::string error;
  writer_ = JournalWriter::start(config_.journal, config_.journal_sync, std::move(net), config_.cell,
                                 clock.origin_ns(), clock.scale(), engine.state(), error);
  dirty_ = false;  // the start record holds the state as it is now
  reports_journaled_ = 0;  // nor the devices' summaries: the next write_reports journals them again
  if (!writer_) {
    // The new net runs; only a crash from now on could not be resumed. Said loudly, not fatal.
    log_.line(LogLevel::ERROR) << "journal: cannot start it anew for the reloaded net: " << error
                               << "; the cell runs unjournaled\n";
  }
}

void JournalKeeper::record(std::span<const engine::EngineEvent> events, std::size_t i,
                           const engine::Engine& engine) {
  if (!writer_) return;
  const net::CompiledNet& net = engine.net();
  std::visit(
      base::Overloaded{
          [&](const engine::FiringEvent& e) {
            writer_->fired(e.transition, engine.state(), engine::commands_of_firing(events.subspan(i + 1)));
          },
          // Write-ahead: a command no journal knows of never reaches a device, so a resume never sends one
          // twice.
          [&](const engine::CommandEvent& e) {
            writer_->command_sent(e.place, e.command_seq, net.actions[e.action].device, engine.state());
          },
          [&](const auto&) { dirty_ = true; },
      },
      events[i]);
}

void JournalKeeper::chose(net::TransitionId t, const std::string& conflict, const engine::Engine& engine) {
  if (!writer_) return;
  writer_->chose(t, conflict, engine.state());
  dirty_ = false;  // the record holds the state as it is now
}

bool JournalKeeper::write_changes(const engine::Engine& engine, std::uint64_t alarms) {
  if (!writer_) return true;
  if (dirty_) {
    dirty_ = false;
    writer_->changed(engine.state(), alarms);
  }
  writer_->tick();
  if (writer_->failure().empty()) return true;
  log_.line(LogLevel::ERROR) << "journal failed: " << writer_->failure()
                             << "; stopping the cell (it could not be resumed)\n";
  return false;
}

void JournalKeeper::write_reports(const DeviceReports& reports, const engine::Engine& engine) {
  if (!writer_ || reports.changes() == reports_journaled_) return;
  reports_journaled_ = reports.changes();
  writer_->reported(reports.reports_json(), engine.state());
}

void JournalKeeper::stopped(const engine::Engine& engine, std::uint64_t alarms) {
  if (!writer_) return;
  write_changes(engine, alarms);
  writer_->stopped(engine.state());
}

}  // namespace cellnet::runtime::detail
