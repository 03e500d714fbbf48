// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The marking journal: every firing, every command sent and every other change of a running cell's
/// state, appended as numbered, checksummed records, so that `cellnet run --resume` goes on after a crash.
///
/// A record is one line: eight hex digits of the CRC-32 of the JSON text that follows, a space, the JSON
/// object (`seq` counts records from 0, `kind` is start, fire, command, choice, update, resume or stop), a newline.
/// A record holds only what changed since the record before it; the `start` record holds the first state.

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "cellnet/runtime/journal_reader.hpp"

namespace cellnet::runtime {

namespace detail {
class StateCodec;
}

/// Appends the records of one running cell.
/// @note The engine thread only. Each record is one write(2), so a killed supervisor loses no record it
/// wrote; the sync policy decides when they are forced to disk (what a power loss can take).
class JournalWriter {
 public:
  /// Starts journal `path` for a fresh run (an existing file is renamed to PATH.old first) with its first
  /// state.
  static std::unique_ptr<JournalWriter> start(const std::string& path, const JournalSyncPolicy& policy,
                                              std::shared_ptr<const net::CompiledNet> net,
                                              const std::string& cell, std::int64_t clock_origin_ns,
                                              double time_scale, const engine::EngineState& initial,
                                              std::string& error);
  /// Continues journal `path` after `image` with a `resume` record; damage past the image's intact records is
  /// cut off (the whole damaged file is kept as PATH.damaged).
  static std::unique_ptr<JournalWriter> resume(const std::string& path, const JournalSyncPolicy& policy,
                                               std::shared_ptr<const net::CompiledNet> net,
                                               const JournalImage& image, std::string& error);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// Transition `t` fired; `marked_actions` are the action places it marked, whose commands follow.
  void fired(net::TransitionId t, const engine::EngineState& after,
             std::span<const net::PlaceId> marked_actions);
  /// Command `seq` of `place` is about to go to `device`: forced to disk whatever the policy (write-ahead).
  void command_sent(net::PlaceId place, std::uint64_t seq, const std::string& device,
                    const engine::EngineState& after);
  /// The upper level chose transition `t` in the external conflict at place `conflict` (it fires next).
  void chose(net::TransitionId t, const std::string& conflict, const engine::EngineState& after);
  /// Anything else changed (a status, a signal, an alarm, an acknowledgement); `alarms` counts raised alarms.
  void changed(const engine::EngineState& after, std::uint64_t alarms);
  /// The devices' summaries changed (`reports`: what DeviceReports::reports_json() gives), so a resume keeps
  /// them for the exit summary.
  void reported(const nlohmann::json& reports, const engine::EngineState& after);
  /// The cell stops in order.
  void stopped(const engine::EngineState& last);
  /// Batch policy: forces the records to disk once batch_ms have passed since the oldest unforced one.
  void tick();
  /// Why writing failed ("" while it works); after a failure nothing more is written.
  [[nodiscard]] const std::string& failure() const { return failure_; }

 private:
  JournalWriter(std::string path, int fd, const JournalSyncPolicy& policy,
                std::shared_ptr<const net::CompiledNet> net);
  void append(const std::string& kind, const engine::EngineState& after, nlohmann::json extra,
              bool force_sync);
  void sync();

  std::string path_;
  int fd_ = -1;
  JournalSyncPolicy policy_;
  std::shared_ptr<const net::CompiledNet> net_;
  std::unique_ptr<detail::StateCodec> codec_;
  engine::EngineState last_;
  std::uint64_t seq_ = 0;
  std::uint64_t alarms_ = 0;
  std::uint32_t unsynced_ = 0;
  std::int64_t oldest_unsynced_ns_ = 0;
  std::string failure_;
};

}  // namespace cellnet::runtime
