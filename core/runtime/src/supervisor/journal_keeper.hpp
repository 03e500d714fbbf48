// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cell's journal: read for a resume, written from the engine's outbox (write-ahead), started anew on reload.

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>

#include "cellnet/engine/engine.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/journal_reader.hpp"
#include "cellnet/runtime/journal_writer.hpp"
#include "supervisor/cell_log.hpp"
#include "supervisor/device_reports.hpp"

namespace cellnet::runtime::detail {

/// Keeps the journal of a cell that has one (`journal:` in its configuration); without one every call is a no-op.
/// @note The engine thread only; record() of a command forces the journal to disk before it returns.
class JournalKeeper {
 public:
  JournalKeeper(const CellConfig& config, const CellLog& log, std::ostream& err) : config_(config), log_(log), err_(err) {}

  /// The net file a resume runs: the one the journal was written for (a net reloaded on-line started the journal
  /// anew with its own file), else the configuration's.
  [[nodiscard]] std::string net_file(bool resume) const;
  /// --resume: reads the journal written for `net`; the cell clock goes on from where it was. False (with the
  /// reason written to err) when there is nothing to resume from.
  bool read_for_resume(const net::CompiledNet& net, bool intact, CellClock& clock);
  /// What a resume goes on from (empty for a fresh start).
  [[nodiscard]] const std::optional<JournalImage>& resumed() const { return resumed_; }
  /// Resume: `engine` continues from the image; a restored command's timeout moves on by the time the cell was
  /// down (its device stopped its motion meanwhile).
  void restore(engine::Engine& engine, const CellClock& clock) const;
  /// Opens the journal (a fresh one, or the resumed one continued). False (reason to err) when it cannot be.
  bool open(std::shared_ptr<const net::CompiledNet> net, const engine::Engine& engine, const CellClock& clock);
  /// After a reload: the journal starts anew (the old one kept as JOURNAL.old) with the new net.
  void restart(std::shared_ptr<const net::CompiledNet> net, const engine::Engine& engine, const CellClock& clock);

  /// The write phase's record of `events[i]` (a firing or a command; the rest only make the state dirty).
  void record(std::span<const engine::EngineEvent> events, std::size_t i, const engine::Engine& engine);
  /// The upper level chose `t` in the external conflict at place `conflict` (a `choice` record).
  void chose(net::TransitionId t, const std::string& conflict, const engine::Engine& engine);
  /// Journals what changed since the last record and forces a due batch to disk; false (logged) when it failed.
  bool write_changes(const engine::Engine& engine, std::uint64_t alarms);
  /// Journals the devices' summaries when they changed since the last call, so a resume prints them again.
  void write_reports(const DeviceReports& reports, const engine::Engine& engine);
  /// The cell stops in order.
  void stopped(const engine::Engine& engine, std::uint64_t alarms);
  /// True when the cell has a journal.
  [[nodiscard]] bool on() const { return writer_ != nullptr; }

 private:
  const CellConfig& config_;
  const CellLog& log_;
  std::ostream& err_;
  std::optional<JournalImage> resumed_;
  std::unique_ptr<JournalWriter> writer_;
  bool dirty_ = false;
  std::uint64_t reports_journaled_ = 0;  ///< DeviceReports::changes() at the last write_reports
};

}  // namespace cellnet::runtime::detail
