// SPDX-License-Identifier: Apache-2.0
// Appends a running cell's journal records: one write(2) each, forced to disk as the sync policy says.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <time.h>

#include "journal/journal_record.hpp"
#include "cellnet/base/hash.hpp"
#include "cellnet/net/identity.hpp"
#include "cellnet/runtime/journal_reader.hpp"
#include "cellnet/runtime/journal_writer.hpp"

namespace cellnet::runtime {
namespace {

using nlohmann::json;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::string errno_text(const std::string& what) { return what + ": " + std::strerror(errno); }

/// Makes a new file's name durable too: fsync of the folder that holds it.
void sync_folder(const std::string& path) {
  const auto folder = std::filesystem::absolute(path).parent_path();
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

JournalWriter::JournalWriter(std::string path, int fd, const JournalSyncPolicy& policy,
                             std::shared_ptr<const net::CompiledNet> net)
    : path_(std::move(path)),
      fd_(fd),
      policy_(policy),
      net_(std::move(net)),
      codec_(std::make_unique<detail::StateCodec>(*net_)) {}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) {
    sync();
    ::close(fd_);
  }
}

std::unique_ptr<JournalWriter> JournalWriter::start(const std::string& path, const JournalSyncPolicy& policy,
                                                    std::shared_ptr<const net::CompiledNet> net, const std::string& cell,
                                                    std::int64_t clock_origin_ns, double time_scale,
                                                    const engine::EngineState& initial, std::string& error) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    // The journal of the run before stays readable beside the new one, until the next fresh start.
    std::filesystem::rename(path, path + ".old", ec);
    if (ec) {
      error = path + ": cannot keep the previous journal as " + path + ".old: " + ec.message();
      return nullptr;
    }
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = errno_text(path + ": cannot create the journal");
    return nullptr;
  }
  std::unique_ptr<JournalWriter> writer(new JournalWriter(path, fd, policy, net));
  writer->last_ = detail::empty_state(*net);
  json header = {{"format", detail::JOURNAL_FORMAT},   {"cell", cell},
                 {"net", net->file},                   {"net_id", base::to_hex(net::structure_hash(*net))},
                 {"clock_origin_ns", clock_origin_ns}, {"time_scale", time_scale},
                 {"pid", ::getpid()}};
  writer->append("start", initial, std::move(header), true);
  sync_folder(path);
  if (!writer->failure_.empty()) {
    error = writer->failure_;
    return nullptr;
  }
  return writer;
}

std::unique_ptr<JournalWriter> JournalWriter::resume(const std::string& path, const JournalSyncPolicy& policy,
                                                     std::shared_ptr<const net::CompiledNet> net,
                                                     const JournalImage& image, std::string& error) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > image.intact_bytes) {
    // Only what follows the last intact record is cut, and the file as it was stays for a post-mortem.
    std::filesystem::copy_file(path, path + ".damaged", std::filesystem::copy_options::overwrite_existing, ec);
    if (ec || ::truncate(path.c_str(), static_cast<off_t>(image.intact_bytes)) != 0) {
      error = path + ": cannot cut the damaged end of the journal off" + (ec ? ": " + ec.message() : "");
      return nullptr;
    }
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) {
    error = errno_text(path + ": cannot open the journal");
    return nullptr;
  }
  std::unique_ptr<JournalWriter> writer(new JournalWriter(path, fd, policy, std::move(net)));
  writer->last_ = image.engine;
  writer->seq_ = image.records;
  writer->alarms_ = image.alarms;
  writer->append("resume", image.engine, {{"pid", ::getpid()}}, true);
  if (!writer->failure_.empty()) {
    error = writer->failure_;
    return nullptr;
  }
  return writer;
}

void JournalWriter::fired(net::TransitionId t, const engine::EngineState& after, std::span<const net::PlaceId> marked_actions) {
  json extra = {{"transition", net_->transition_ids[t]}};
  if (!marked_actions.empty()) {
    json marked = json::array();
    for (net::PlaceId p : marked_actions) marked.push_back(net_->place_ids[p]);
    extra["marked"] = std::move(marked);
  }
  append("fire", after, std::move(extra), false);
}

void JournalWriter::command_sent(net::PlaceId place, std::uint64_t seq, const std::string& device,
                                 const engine::EngineState& after) {
  append("command", after, {{"place", net_->place_ids[place]}, {"command", seq}, {"device", device}}, true);
}

void JournalWriter::chose(net::TransitionId t, const std::string& conflict, const engine::EngineState& after) {
  append("choice", after, {{"transition", net_->transition_ids[t]}, {"conflict", conflict}}, false);
}

void JournalWriter::changed(const engine::EngineState& after, std::uint64_t alarms) {
  if (alarms == alarms_ && after == last_) return;  // a change undone before it was journaled
  json extra = json::object();
  if (alarms != alarms_) extra["alarms"] = alarms;
  alarms_ = alarms;
  append("update", after, std::move(extra), false);
}

void JournalWriter::reported(const json& reports, const engine::EngineState& after) {
  append("update", after, {{"reports", reports}}, false);
}

void JournalWriter::stopped(const engine::EngineState& last) { append("stop", last, json::object(), true); }

void JournalWriter::append(const std::string& kind, const engine::EngineState& after, json extra, bool force_sync) {
  if (!failure_.empty()) return;
  extra["seq"] = seq_;
  extra["kind"] = kind;
  codec_->write_difference(last_, after, extra);
  const std::string line = detail::record_line(extra);
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failure_ = errno_text(path_ + ": cannot append journal record " + std::to_string(seq_));
      return;
    }
    written += static_cast<std::size_t>(n);
  }
  last_ = after;
  ++seq_;
  if (unsynced_++ == 0) oldest_unsynced_ns_ = monotonic_ns();
  if (force_sync || policy_.every || unsynced_ >= policy_.batch_records) sync();
}

void JournalWriter::tick() {
  if (unsynced_ > 0 && static_cast<double>(monotonic_ns() - oldest_unsynced_ns_) >= policy_.batch_ms * 1e6) sync();
}

void JournalWriter::sync() {
  if (unsynced_ == 0 || !failure_.empty()) return;
  if (::fdatasync(fd_) != 0) failure_ = errno_text(path_ + ": cannot force the journal to disk");
  unsynced_ = 0;
}

}  // namespace cellnet::runtime
