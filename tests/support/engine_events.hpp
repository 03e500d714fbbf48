// SPDX-License-Identifier: Apache-2.0
#pragma once
// What an engine did, read off its outbox by name: the tests' view of the one-way cycle.

#include <cstdint>
#include <string>
#include <vector>

#include "cellnet/base/overloaded.hpp"
#include "cellnet/engine/engine.hpp"

namespace cellnet::test {

/// Drains an engine's outbox into lists of names; every accessor drains first, so a test reads what the engine
/// did up to now.
class EngineEvents {
 public:
  explicit EngineEvents(engine::Engine& engine) : engine_(&engine) {}
  /// Follows another engine (a hot reload's), draining the one followed so far first.
  void follow(engine::Engine& engine) {
    drain();
    engine_ = &engine;
  }
  /// Reads the outbox into the lists.
  void drain() {
    const net::CompiledNet& net = engine_->net();
    engine_->drain(base::Overloaded{
        [&](const engine::FiringEvent& e) { fired_.push_back(net.transition_ids[e.transition]); },
        [&](const engine::CommandEvent& e) {
          commands_.push_back(net.place_ids[e.place]);
          command_seqs_.push_back(e.command_seq);
        },
        [&](const engine::AlarmEvent& e) { alarms_.push_back(net.signals[e.signal].name); },
        [&](const engine::HoldEvent& e) {
          holds_.push_back((e.held ? "held " : "continued ") + net.transition_ids[e.transition]);
        },
        [](const auto&) {},
    });
  }
  const std::vector<std::string>& fired() { return drained(fired_); }
  const std::vector<std::string>& commands() { return drained(commands_); }
  const std::vector<std::uint64_t>& command_seqs() {
    drain();
    return command_seqs_;
  }
  const std::vector<std::string>& alarms() { return drained(alarms_); }
  const std::vector<std::string>& holds() { return drained(holds_); }

 private:
  const std::vector<std::string>& drained(const std::vector<std::string>& list) {
    drain();
    return list;
  }

  engine::Engine* engine_;
  std::vector<std::string> fired_, commands_, alarms_, holds_;
  std::vector<std::uint64_t> command_seqs_;
};

}  // namespace cellnet::test
