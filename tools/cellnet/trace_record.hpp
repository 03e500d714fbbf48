// SPDX-License-Identifier: Apache-2.0
#pragma once
// The record `cellnet trace --record` writes and `cellnet replay` reads: JSON lines. Line 1 is the header
// (`type: header`, format `cellnet-record`, version 1, the net file and its content hash, the config file and
// its hash, the net tables, whether the record starts at the cell's first event); then one decoded event per
// line, exactly as `--json` prints them, `lost` lines where the tracer lagged, and a last `end` line.

#include <cstdint>
#include <istream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "trace_decoder.hpp"

namespace cellnet::cli {

/// "fnv1a64:<16 hex digits>" of a file's bytes, or "" when it cannot be read.
std::string file_hash(const std::string& path);

/// The header line of a record.
nlohmann::json record_header(const NetTables& tables, std::uint64_t start_event);

/// A record read back.
struct Record {
  nlohmann::json header;
  std::vector<nlohmann::json> events;  ///< every line after the header that is an event
  std::vector<std::size_t> event_lines;  ///< the line of each event in the file (for FILE:LINE:COL messages)
  std::uint64_t lost = 0;              ///< events the tracer lost while recording
  bool ended = false;                  ///< the `end` line was there (the tracer finished in order)
  std::string end_reason;              ///< its reason: "cell stopped", "interrupted"
};

/// Reads a record; on a problem returns false with `error` as FILE:LINE:COL: message.
bool read_record(std::istream& in, const std::string& file, Record& record, std::string& error);

/// read_record of the file `path` (a file that cannot be opened is an error too).
bool read_record_file(const std::string& path, Record& record, std::string& error);

}  // namespace cellnet::cli
