// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Reading the marking journal back: the image `cellnet run --resume` goes on from.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/runtime/cell_statistics.hpp"
#include "cellnet/net/compiled_net.hpp"

namespace cellnet::runtime {

/// What a journal restores: the last journaled engine state and the supervisor's bookkeeping.
struct JournalImage {
  engine::EngineState engine;
  /// Action places that a journaled firing marked and whose command was never journaled as sent: no device
  /// got it (commands are journaled before they are sent), so the resumed cell sends it.
  std::vector<net::PlaceId> unsent;
  /// The device of each running command, by place (from the `command` records).
  std::map<net::PlaceId, std::string> running_device;
  std::map<std::string, std::uint64_t> commands_per_device;
  std::uint64_t alarms = 0;
  std::int64_t clock_origin_ns = 0;  ///< the cell clock's origin, so the resumed cell's clock goes on
  double time_scale = 1;
  std::uint64_t records = 0;       ///< intact records
  std::uint64_t intact_bytes = 0;  ///< where the intact records end in the file
  std::uint64_t resumes = 0;       ///< how often this journal was resumed before
  bool clean_stop = false;         ///< the last record is an orderly stop
  std::string damage;              ///< with resume_intact: what was wrong after the last intact record, else ""
  /// The figures of the journaled run (firings, commands and their ends at the journal's clock), so that the
  /// resumed cell's statistics and exit summary count what came before the crash.
  CellStatistics statistics;
  /// The devices' last journaled summaries (`[{device, name, value, time_s, each_s}]`), or an empty list.
  nlohmann::json reports = nlohmann::json::array();
};

/// A read journal, or why it cannot be used.
struct JournalReadResult {
  std::optional<JournalImage> image;
  std::string error;  ///< "FILE:LINE: record N ..." when image is empty
};

/// Reads journal `path` of a cell that runs `net`. Damage (a truncated, corrupt, missing or repeated record,
/// or one that names what the net does not have) is an error naming the file and the record, unless
/// `resume_intact`: then the image ends at the last intact record before the damage, and `damage` says what.
JournalReadResult read_journal(const std::string& path, const net::CompiledNet& net, bool resume_intact);

/// The records of journal `path` in order, each its JSON, up to the first damaged line; empty when the file cannot
/// be read.
std::vector<nlohmann::json> journal_records(const std::string& path);

/// True when `path` names a file with something in it: a run before this one left records to resume from.
bool journal_holds_records(const std::string& path);

/// The net file journal `path` was written for (its first record's), or "" when it cannot be read.
std::string journal_net_file(const std::string& path);

}  // namespace cellnet::runtime
