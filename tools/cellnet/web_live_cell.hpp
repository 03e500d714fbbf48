// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet web`: what the page is told about one running cell. Follows the cell's trace ring, polls its status,
// keeps the page's model (marking, firing counters, last end status per place, the recent event log), and
// passes the page's operator actions to the cell's control socket.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "trace_follower.hpp"

namespace cellnet::cli {

/// The web server's view of one cell, attached from outside like `cellnet trace`.
/// @note Not thread-safe: the web server's one thread calls everything. attach(), tick() and answer() may block
///       on the cell's control socket (bounded by its timeouts).
class WebLiveCell {
 public:
  /// `token`: what every action must carry when not empty; `read_only`: refuse every action that changes the cell.
  WebLiveCell(std::string cell, bool read_only, std::string token, std::ostream& err);

  /// Attaches to the running cell: OK, NO_CELL or RUNTIME_FAULT.
  int attach();
  /// One frame of the feed: reads what the cell did since the last frame, polls its status now and then,
  /// notices it stop (and come back). Returns the frames to send to every client, JSON text each.
  std::vector<std::string> tick(bool clients_connected);
  /// Everything a page needs to draw the cell now: {"type": "snapshot", ...}.
  [[nodiscard]] std::string snapshot() const;
  /// The answer to a page's message {"id", "action", "args", "token"}: {"type": "reply", "id", "action", "ok",
  /// "result" | "error": {"code", "message"}}.
  std::string answer(const std::string& message, const std::string& client);

 private:
  void reset_model();
  /// `save_layout` {positions: {ID: [x, y]}}: into the running net file's `layout:` section.
  std::string save_layout_reply(const nlohmann::json& id, const nlohmann::json& args, const std::string& client);
  void take(nlohmann::json& event, nlohmann::json& batch);
  void poll_status();
  [[nodiscard]] double now() const;
  [[nodiscard]] nlohmann::json cell_state_frame() const;
  void try_reattach(std::vector<std::string>& frames);

  std::string cell_;
  bool read_only_;
  std::string token_;
  std::ostream& err_;
  std::unique_ptr<TraceFollower> follower_;
  bool alive_ = false;
  nlohmann::json marked_ = nlohmann::json::object();    ///< place -> tokens, only marked places
  std::map<std::string, std::uint64_t> firings_;         ///< per transition, since the web server attached
  nlohmann::json last_status_ = nlohmann::json::object();  ///< place -> its last end status
  nlohmann::json samples_ = nlohmann::json::object();      ///< "device.sample" -> its last values
  std::size_t frame_samples_ = 0;                          ///< sample events in the frame being made
  std::deque<nlohmann::json> log_;                         ///< the most recent events
  nlohmann::json status_;                                  ///< the cell's last `status` answer
  std::chrono::steady_clock::time_point next_status_{};
  std::chrono::steady_clock::time_point next_attach_{};
};

}  // namespace cellnet::cli
