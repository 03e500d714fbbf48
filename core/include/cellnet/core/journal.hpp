#pragma once
/// @file The marking journal: every firing, every command sent and every other change of a running cell's
/// state, appended as numbered, checksummed records, so that `cellnet run --resume` goes on after a crash.
///
/// A record is one line: eight hex digits of the CRC-32 of the JSON text that follows, a space, the JSON
/// object (`seq` counts records from 0, `kind` is start, fire, command, update, resume or stop), a newline.
/// A record holds only what changed since the record before it; the `start` record holds the first state.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cellnet/core/cell_config.hpp"
#include "cellnet/core/compiled_net.hpp"
#include "cellnet/core/engine.hpp"

namespace cellnet::core {

namespace detail {
class StateCodec;
}

/// What a journal restores: the last journaled engine state and the supervisor's bookkeeping.
struct JournalImage {
  EngineState engine;
  /// Action places that a journaled firing marked and whose command was never journaled as sent: no device
  /// got it (commands are journaled before they are sent), so the resumed cell sends it.
  std::vector<PlaceId> unsent;
  /// The device of each running command, by place (from the `command` records).
  std::map<PlaceId, std::string> running_device;
  std::map<std::string, std::uint64_t> commands_per_device;
  std::uint64_t alarms = 0;
  std::int64_t clock_origin_ns = 0;  ///< the cell clock's origin, so the resumed cell's clock goes on
  double time_scale = 1;
  std::uint64_t records = 0;       ///< intact records
  std::uint64_t intact_bytes = 0;  ///< where the intact records end in the file
  std::uint64_t resumes = 0;       ///< how often this journal was resumed before
  bool clean_stop = false;         ///< the last record is an orderly stop
  std::string damage;              ///< with resume_intact: what was wrong after the last intact record, else ""
};

/// A read journal, or why it cannot be used.
struct JournalReadResult {
  std::optional<JournalImage> image;
  std::string error;  ///< "FILE:LINE: record N ..." when image is empty
};

/// Reads journal `path` of a cell that runs `net`. Damage (a truncated, corrupt, missing or repeated record,
/// or one that names what the net does not have) is an error naming the file and the record, unless
/// `resume_intact`: then the image ends at the last intact record before the damage, and `damage` says what.
JournalReadResult read_journal(const std::string& path, const CompiledNet& net, bool resume_intact);

/// The net file journal `path` was written for (its first record's), or "" when it cannot be read.
std::string journal_net_file(const std::string& path);

/// The identity of a net for a journal: a hash of its place, transition and signal names.
std::string journal_net_identity(const CompiledNet& net);

/// Appends the records of one running cell.
/// @note The engine thread only. Each record is one write(2), so a killed supervisor loses no record it
/// wrote; the sync policy decides when they are forced to disk (what a power loss can take).
class JournalWriter {
 public:
  /// Starts journal `path` for a fresh run (an existing file is renamed to PATH.old first) with its first state.
  static std::unique_ptr<JournalWriter> start(const std::string& path, const JournalSyncPolicy& policy,
                                              std::shared_ptr<const CompiledNet> net, const std::string& cell,
                                              std::int64_t clock_origin_ns, double time_scale,
                                              const EngineState& initial, std::string& error);
  /// Continues journal `path` after `image` with a `resume` record; damage past the image's intact records is
  /// cut off (the whole damaged file is kept as PATH.damaged).
  static std::unique_ptr<JournalWriter> resume(const std::string& path, const JournalSyncPolicy& policy,
                                               std::shared_ptr<const CompiledNet> net, const JournalImage& image,
                                               std::string& error);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// Transition `t` fired; `marked_actions` are the action places it marked, whose commands follow.
  void fired(TransitionId t, const EngineState& after, std::span<const PlaceId> marked_actions);
  /// Command `seq` of `place` is about to go to `device`: forced to disk whatever the policy (write-ahead).
  void command_sent(PlaceId place, std::uint64_t seq, const std::string& device, const EngineState& after);
  /// Anything else changed (a status, a signal, an alarm, an acknowledgement); `alarms` counts raised alarms.
  void changed(const EngineState& after, std::uint64_t alarms);
  /// The cell stops in order.
  void stopped(const EngineState& last);
  /// Batch policy: forces the records to disk once batch_ms have passed since the oldest unforced one.
  void tick();
  /// Why writing failed ("" while it works); after a failure nothing more is written.
  [[nodiscard]] const std::string& failure() const { return failure_; }
  /// Records written by this writer and before it (the next record's seq).
  [[nodiscard]] std::uint64_t next_seq() const { return seq_; }

 private:
  JournalWriter(std::string path, int fd, const JournalSyncPolicy& policy, std::shared_ptr<const CompiledNet> net);
  void append(const std::string& kind, const EngineState& after, nlohmann::json extra, bool force_sync);
  void sync();

  std::string path_;
  int fd_ = -1;
  JournalSyncPolicy policy_;
  std::shared_ptr<const CompiledNet> net_;
  std::unique_ptr<detail::StateCodec> codec_;
  EngineState last_;
  std::uint64_t seq_ = 0;
  std::uint64_t alarms_ = 0;
  std::uint32_t unsynced_ = 0;
  std::int64_t oldest_unsynced_ns_ = 0;
  std::string failure_;
};

}  // namespace cellnet::core
