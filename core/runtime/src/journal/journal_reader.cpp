// SPDX-License-Identifier: Apache-2.0
// Reads a journal back: checks every record's checksum and number, and replays the differences into a state.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "journal/journal_record.hpp"
#include "cellnet/base/hash.hpp"
#include "cellnet/net/identity.hpp"
#include "cellnet/runtime/journal_reader.hpp"
#include "cellnet/runtime/journal_writer.hpp"

namespace cellnet::runtime {
namespace {

using nlohmann::json;

bool hex_crc(std::string_view text, std::uint32_t& out) {
  if (text.size() != 8) return false;
  out = 0;
  for (const char c : text) {
    out <<= 4;
    if (c >= '0' && c <= '9') {
      out |= static_cast<std::uint32_t>(c - '0');
    } else if (c >= 'a' && c <= 'f') {
      out |= static_cast<std::uint32_t>(c - 'a' + 10);
    } else {
      return false;
    }
  }
  return true;
}

/// One journal line split into its checksum and body (`CCCCCCCC {json}`), and whether they agree.
struct CheckedLine {
  bool has_checksum = false;
  std::uint32_t stored = 0;
  std::uint32_t computed = 0;
  std::string_view body;
  [[nodiscard]] bool ok() const { return has_checksum && stored == computed; }
};

CheckedLine check_line(std::string_view line) {
  CheckedLine out;
  if (line.size() < 10 || line[8] != ' ' || !hex_crc(line.substr(0, 8), out.stored)) return out;
  out.has_checksum = true;
  out.body = line.substr(9);
  out.computed = detail::crc32(out.body);
  return out;
}

std::string hex8(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "%08x", v);
  return text;
}

}  // namespace

std::vector<json> journal_records(const std::string& path) {
  std::vector<json> records;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    const CheckedLine checked = check_line(line);
    if (!checked.ok()) break;
    json record = json::parse(checked.body, nullptr, false);
    if (record.is_discarded()) break;
    records.push_back(std::move(record));
  }
  return records;
}

bool journal_holds_records(const std::string& path) {
  std::error_code ec;
  return !path.empty() && std::filesystem::file_size(path, ec) > 0 && !ec;
}

std::string journal_net_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string first;
  if (!in || !std::getline(in, first)) return {};
  const CheckedLine line = check_line(first);
  if (!line.ok()) return {};  // read_journal says what is wrong with it
  const json record = json::parse(line.body, nullptr, false);
  if (record.is_discarded() || !record.is_object() || record.value("kind", "") != "start") return {};
  return record.value("net", "");
}


JournalReadResult read_journal(const std::string& path, const net::CompiledNet& net, bool resume_intact) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {std::nullopt, path + ": cannot read the journal (nothing to resume from)"};
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.empty()) return {std::nullopt, path + ": the journal is empty (nothing to resume from)"};

  const detail::StateCodec codec(net);
  JournalImage image;
  image.engine = detail::empty_state(net);
  image.statistics = CellStatistics(cycle_of(net));
  // The commands the statistics saw start, by place: one ends when the journaled state no longer runs it.
  std::map<net::PlaceId, std::uint64_t> timed;
  std::set<net::PlaceId> unsent;
  // Per place, the command the journal knows went to a device: one a `command` record names, or one the start
  // record's state holds (carried over by a reload, or the initial marking's, which its device is asked about).
  std::vector<std::uint64_t> journaled(net.place_count(), 0);
  std::size_t pos = 0;
  std::uint64_t line = 0;
  std::string damage;
  while (pos < text.size()) {
    ++line;
    const std::uint64_t seq = line - 1;
    const std::string where = path + ":" + std::to_string(line) + ": journal record " + std::to_string(seq);
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      damage = where + " is truncated (" + std::to_string(text.size() - pos) +
               " bytes without an end of line: the write of it was cut short)";
      break;
    }
    const std::string_view record_text(text.data() + pos, end - pos);
    const CheckedLine checked = check_line(record_text);
    if (!checked.has_checksum) {
      damage = where + " is damaged: it does not start with a checksum";
      break;
    }
    const std::string_view body = checked.body;
    if (!checked.ok()) {
      damage = where + " is damaged: checksum " + hex8(checked.computed) + " does not match the stored " +
               hex8(checked.stored);
      break;
    }
    const json record = json::parse(body, nullptr, false);
    if (record.is_discarded() || !record.is_object() || !record.contains("seq") || !record["seq"].is_number_unsigned() ||
        !record.contains("kind") || !record["kind"].is_string()) {
      damage = where + " is damaged: not a journal record";
      break;
    }
    if (record["seq"].get<std::uint64_t>() != seq) {
      damage = where + " has sequence number " + std::to_string(record["seq"].get<std::uint64_t>()) +
               ": a record is missing or repeated before it";
      break;
    }
    const std::string kind = record["kind"];
    if (seq == 0) {
      if (kind != "start" || record.value("format", 0) != detail::JOURNAL_FORMAT) {
        return {std::nullopt, where + " is not the start of a journal of this cellnet (format " +
                                  std::to_string(detail::JOURNAL_FORMAT) + ")"};
      }
      if (record.value("net_id", "") != base::to_hex(net::structure_hash(net))) {
        // Not damage: resuming another net's marking would be wrong whatever the flags say.
        return {std::nullopt, where + ": the journal was written for another net (" + record.value("net", "?") +
                                  "), not for " + net.file + ": resume needs the net the journal was written for"};
      }
      image.clock_origin_ns = record.value("clock_origin_ns", std::int64_t{0});
      image.time_scale = record.value("time_scale", 1.0);
    } else if (kind != "fire" && kind != "command" && kind != "choice" && kind != "update" && kind != "resume" && kind != "stop") {
      damage = where + " is damaged: unknown kind '" + kind + "'";
      break;
    }
    engine::EngineState next = image.engine;
    if (auto why = codec.apply_difference(record, next); !why.empty()) {
      damage = where + " is damaged: it " + why;
      break;
    }
    image.engine = std::move(next);
    if (seq == 0) journaled = image.engine.running_command;
    const double now = image.engine.now;
    for (auto it = timed.begin(); it != timed.end();) {
      if (image.engine.running_command[it->first] == it->second) {
        ++it;
        continue;
      }
      image.statistics.command_ended(net.place_ids[it->first], it->second, now);
      it = timed.erase(it);
    }
    if (kind == "fire" && record.contains("transition") && record["transition"].is_string()) {
      image.statistics.fired(record["transition"].get<std::string>(), now);
    }
    if (record.contains("reports") && record["reports"].is_array()) image.reports = record["reports"];
    image.statistics.saw_time(now);
    if (kind == "fire" && record.contains("marked") && record["marked"].is_array()) {
      for (const auto& p : record["marked"]) {
        const auto place = p.is_string() ? codec.place(p.get<std::string>()) : -1;
        if (place >= 0) unsent.insert(static_cast<net::PlaceId>(place));
      }
    } else if (kind == "command") {
      const auto place = codec.place(record.value("place", ""));
      const std::string device = record.value("device", "");
      if (place >= 0) {
        unsent.erase(static_cast<net::PlaceId>(place));
        image.running_device[static_cast<net::PlaceId>(place)] = device;
        journaled[static_cast<std::size_t>(place)] = record.value("command", std::uint64_t{0});
        const std::uint64_t command = journaled[static_cast<std::size_t>(place)];
        if (command != 0 && image.engine.running_command[static_cast<std::size_t>(place)] == command) {
          image.statistics.command_started(net.place_ids[static_cast<std::size_t>(place)], device, command, now);
          timed[static_cast<net::PlaceId>(place)] = command;
        }
      }
      ++image.commands_per_device[device];
    } else if (kind == "resume") {
      ++image.resumes;
    }
    if (record.contains("alarms") && record["alarms"].is_number_unsigned()) image.alarms = record["alarms"];
    image.clean_stop = kind == "stop";
    image.records = seq + 1;
    image.intact_bytes = end + 1;
    pos = end + 1;
  }
  if (!damage.empty()) {
    if (!resume_intact || image.records == 0) {
      return {std::nullopt, damage + "; refusing to resume from a damaged journal" +
                                (image.records > 0 ? " (--resume-intact resumes from record " +
                                                         std::to_string(image.records - 1) + ", the last intact one)"
                                                   : "")};
    }
    image.damage = damage;
  }
  // A record's state may hold a command its firing sent after the record was written (the engine fires a batch,
  // then the supervisor journals each firing and each command before it sends it): without its own `command`
  // record it never reached a device, so the resumed cell sends it (write-ahead).
  auto& state = image.engine;
  for (net::PlaceId p = 0; p < net.place_count(); ++p) {
    const std::uint64_t running = state.running_command[p];
    if (running == 0 || journaled[p] == running) continue;
    state.running_command[p] = 0;
    state.timeouts.erase(std::remove_if(state.timeouts.begin(), state.timeouts.end(),
                                        [&](const auto& t) { return t.command_seq == running; }),
                         state.timeouts.end());
    unsent.insert(p);
  }
  for (net::PlaceId p : unsent) {
    // A place whose command was journaled later, or that was emptied meanwhile, waits for nothing.
    if (image.engine.tokens[p] > 0 && image.engine.running_command[p] == 0) image.unsent.push_back(p);
  }
  for (auto it = image.running_device.begin(); it != image.running_device.end();) {
    it = image.engine.running_command[it->first] == 0 ? image.running_device.erase(it) : std::next(it);
  }
  return {std::move(image), {}};
}

}  // namespace cellnet::runtime
