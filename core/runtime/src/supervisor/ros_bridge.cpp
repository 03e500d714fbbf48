// SPDX-License-Identifier: Apache-2.0
// A cell's ROS 2 topics: JSON lines of its firings and alarms, its marking per place, and signals in.
#include "supervisor/ros_bridge.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <utility>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/base/overloaded.hpp"
#include "dds_loader.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

/// `1`/`true` or `0`/`false`, as an operator writes a signal's value.
std::optional<bool> signal_value(const std::string& text) {
  if (text == "1" || text == "true") return true;
  if (text == "0" || text == "false") return false;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> ros_writable_refusals(const RosSettings& settings, const net::CompiledNet& net) {
  std::vector<std::string> out;
  for (const auto& name : settings.writable) {
    const auto s = net.find_signal(name);
    if (s >= 0 && net.signals[static_cast<std::size_t>(s)].kind == net::GateKind::SIGNAL &&
        !net.is_derived(static_cast<net::SignalId>(s))) {
      continue;
    }
    out.push_back(base::format_compiler_style(base::Diagnostic{
        settings.where, "`ros.ros_writable` names '" + name + "', which is no external signal of net " + net.name +
                            (s >= 0 ? " (it is a device status, an alarm or derived)" : "")}));
  }
  return out;
}

RosBridge::RosBridge(const CellConfig& config, std::string cell, std::string controller)
    : file_(config.file), writable_(config.ros.writable), cell_(std::move(cell)), controller_(std::move(controller)) {
  settings_.domain = config.ros.domain;
  settings_.config_file = config.ros.config;
}

std::unique_ptr<RosBridge> RosBridge::open(const CellConfig& config, const std::string& cell,
                                           const std::string& controller,
                                           std::shared_ptr<const net::CompiledNet> net, std::function<void()> wake,
                                           std::ostream& err) {
  std::unique_ptr<RosBridge> sut(new RosBridge(config, cell, controller));
  sut->wake_ = std::move(wake);
  if (!sut->connect(std::move(net), err)) return nullptr;
  return sut;
}

bool RosBridge::connect(std::shared_ptr<const net::CompiledNet> net, std::ostream& err) {
  topics_.reset();  // a reload's new topics replace the old net's (one participant at a time)
  auto dds = dds_library("`ros.topics`");
  auto topics = dds ? dds.value()->open_ros_topics(cell_, net->place_ids, settings_, wake_)
                    : ipc::Result<std::unique_ptr<ipc::RosTopics>>(dds.error());
  if (!topics) {
    err << base::format_compiler_style({{file_}, "ROS 2 topics of cell '" + cell_ + "': " + topics.error().message})
        << "\n";
    return false;
  }
  topics_ = std::move(topics).value();
  net_ = std::move(net);
  published_.assign(net_->place_count(), -1);
  return true;
}

void RosBridge::record(const engine::EngineEvent& event, const net::CompiledNet& net, const std::string& message) {
  if (!topics_) return;
  std::visit(base::Overloaded{
                 [&](const engine::FiringEvent& e) {
                   json line{{"cell", cell_}, {"transition", net.transition_ids[e.transition]},
                             {"seq", e.seq}, {"time", e.time}};
                   if (!controller_.empty()) line["controller"] = controller_;
                   (void)topics_->publish_firing(line.dump());  // keep-last: a write is never refused for room
                 },
                 [&](const engine::AlarmEvent& e) {
                   json line{{"cell", cell_}, {"alarm", net.signals[e.signal].name},
                             {"place", net.place_ids[e.place]}, {"time", e.time}, {"message", message}};
                   if (!controller_.empty()) line["controller"] = controller_;
                   (void)topics_->publish_alarm(line.dump());
                 },
                 [](const auto&) {},
             },
             event);
}

void RosBridge::publish_marking(const engine::Engine& engine, const std::shared_ptr<const net::CompiledNet>& net,
                                const CellLog& log) {
  if (net != net_) {
    net_ = net;  // tried once per reload
    std::ostringstream why;
    if (!connect(net, why)) {
      log.line(LogLevel::ERROR) << why.str() << "the cell runs on without its ROS 2 topics\n";
    }
  }
  if (!topics_) return;
  const auto marking = engine.marking();
  for (std::size_t p = 0; p < published_.size() && p < marking.size(); ++p) {
    const int marked = marking[p] > 0 ? 1 : 0;
    if (marked == published_[p]) continue;
    if (topics_->publish_marking(p, marked == 1)) published_[p] = marked;
  }
}

RosBridge::Judged RosBridge::refused(std::string why) { return {std::move(why), std::nullopt, false}; }

RosBridge::Judged RosBridge::judge(const std::string& text, const net::CompiledNet& net) const {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return refused("expected NAME=VALUE, e.g. start=1");
  const std::string name = text.substr(0, eq);
  const auto value = signal_value(text.substr(eq + 1));
  if (!value) return refused("the value must be 1, 0, true or false");
  if (std::find(writable_.begin(), writable_.end(), name) == writable_.end()) {
    return refused("signal '" + name + "' is not listed in `ros.ros_writable`");
  }
  const auto s = net.find_signal(name);
  if (s < 0) return {"", std::nullopt, false};  // another controller's signal (a split cell): that one sets it
  return {"", static_cast<net::SignalId>(s), *value};
}

void RosBridge::apply(engine::Engine& engine, const net::CompiledNet& net, const CellLog& log) {
  for (std::string text; topics_ && topics_->take_signal(text);) {
    const Judged judged = judge(text, net);
    if (!judged.refused.empty()) {
      log.line(LogLevel::WARN) << "ROS signal '" << text << "' refused: " << judged.refused << "\n";
    } else if (judged.signal) {
      // A forced signal keeps its forced value, as with `cellnet signal`.
      engine.set_signal(*judged.signal, judged.value);
      log.line() << "ROS signal " << net.signals[*judged.signal].name << " = " << (judged.value ? 1 : 0) << "\n";
    }
  }
}

}  // namespace cellnet::runtime::detail
