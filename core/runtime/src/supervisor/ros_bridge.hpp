// SPDX-License-Identifier: Apache-2.0
#pragma once
// A running cell seen from ROS 2 (issue 15 item 4, `ros: {topics: true}`): the marking, alarms and firings it
// publishes, and the operator signals `ros_writable` lets in.

#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cellnet/engine/engine.hpp"
#include "cellnet/ipc/dds_settings.hpp"
#include "cellnet/ipc/ros_topics.hpp"
#include "cellnet/net/compiled_net.hpp"
#include "cellnet/runtime/cell_config.hpp"
#include "supervisor/cell_log.hpp"

namespace cellnet::runtime::detail {

/// Why `settings.writable` cannot be served by `net` (the whole cell's): FILE:LINE:COL lines, none when it can.
std::vector<std::string> ros_writable_refusals(const RosSettings& settings, const net::CompiledNet& net);

/// One controller's ROS 2 topics, fed from the supervisor's write phase and read in its read phase.
/// @note The engine thread only (the topics' DDS listener only rings `wake`).
class RosBridge {
 public:
  /// The topics of `cell` (the whole cell's name; a part publishes its own places under it) for the places of
  /// `net`; `controller` ("" for a whole cell) goes into every JSON line. nullptr with the reason in `err`.
  static std::unique_ptr<RosBridge> open(const CellConfig& config, const std::string& cell,
                                         const std::string& controller, std::shared_ptr<const net::CompiledNet> net,
                                         std::function<void()> wake, std::ostream& err);

  /// Publishes a firing or an alarm of `net` (`message`: what a device said, for a failed:PLACE) as one JSON line.
  void record(const engine::EngineEvent& event, const net::CompiledNet& net, const std::string& message);
  /// Publishes the marking of every place whose marked state changed (every place the first time). After a
  /// reload (`net` another net) the topics are made anew for its places (a failure is logged to `log`, and the
  /// cell runs on without them).
  void publish_marking(const engine::Engine& engine, const std::shared_ptr<const net::CompiledNet>& net,
                       const CellLog& log);
  /// Sets each signal that came in and is `ros_writable` in `engine`, which runs `net`; logs each one refused
  /// (and why).
  void apply(engine::Engine& engine, const net::CompiledNet& net, const CellLog& log);
  /// True when a signal waits.
  [[nodiscard]] bool pending() const { return topics_ && topics_->pending(); }

 private:
  RosBridge(const CellConfig& config, std::string cell, std::string controller);
  bool connect(std::shared_ptr<const net::CompiledNet> net, std::ostream& err);
  /// What a signal text that came in does: refused (why), or sets `signal` (none: another controller's).
  struct Judged {
    std::string refused;
    std::optional<net::SignalId> signal;
    bool value = false;
  };
  static Judged refused(std::string why);
  [[nodiscard]] Judged judge(const std::string& text, const net::CompiledNet& net) const;

  std::string file_;  ///< the cell file, for messages
  ipc::DdsSettings settings_;
  std::vector<std::string> writable_;
  std::string cell_;
  std::string controller_;
  std::function<void()> wake_;
  std::shared_ptr<const net::CompiledNet> net_;
  std::unique_ptr<ipc::RosTopics> topics_;
  std::vector<int> published_;  ///< per place: 1 marked, 0 empty, -1 not yet published
};

}  // namespace cellnet::runtime::detail
