// why, forces and the off-engine half of a hot reload, for the supervisor's control verbs.
#include "supervisor/live_ops.hpp"

#include <algorithm>

#include "cellnet/net/load.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/base/suggest.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

std::string subject_of(const net::CompiledNet& net, const engine::Blocker& b) {
  switch (b.kind) {
    case engine::Blocker::Kind::INPUT_EMPTY:
    case engine::Blocker::Kind::READ_EMPTY:
    case engine::Blocker::Kind::OUTPUT_FULL:
    case engine::Blocker::Kind::WAITING_COMMAND:
      return net.place_ids[b.index];
    case engine::Blocker::Kind::CHOICE_PENDING:
      return net.transition_ids[b.index];
    case engine::Blocker::Kind::PERMISSIVE_FALSE:
    case engine::Blocker::Kind::INHIBITIVE_TRUE:
    case engine::Blocker::Kind::FORCED:
      break;
  }
  // A gate: a signal, or (place:P) a place; the text quotes it exactly.
  const auto open = b.text.find('\'');
  const auto close = open == std::string::npos ? open : b.text.find('\'', open + 1);
  return close == std::string::npos ? std::string{} : b.text.substr(open + 1, close - open - 1);
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

}  // namespace

json why_json(const engine::Engine& engine, const std::string& transition) {
  const net::CompiledNet& net = engine.net();
  const auto t = net.find_transition(transition);
  if (t < 0) {
    throw ipc::ControlError("no_such_transition", "net '" + net.name + "' has no transition '" + transition + "'" +
                                                      base::did_you_mean(transition, net.transition_ids));
  }
  json clauses = json::array();
  for (const auto& b : engine.why(static_cast<net::TransitionId>(t))) {
    clauses.push_back({{"clause", to_string(b.kind)}, {"subject", subject_of(net, b)}, {"text", b.text}});
  }
  return {{"transition", transition},
          {"enabled", engine.enabled(static_cast<net::TransitionId>(t))},
          {"clauses", clauses}};
}

json forces_json(const engine::Engine& engine) {
  const net::CompiledNet& net = engine.net();
  json out = json::array();
  for (net::SignalId s = 0; s < net.signals.size(); ++s) {
    if (!engine.forced(s)) continue;
    out.push_back({{"signal", net.signals[s].name}, {"value", engine.signal(s)}, {"held", engine.held(s)}});
  }
  return out;
}

std::vector<std::string> unknown_devices(const net::CompiledNet& net, const std::string& cell,
                                         const std::vector<std::string>& devices) {
  std::vector<std::string> out;
  for (const auto& action : net.actions) {
    if (std::find(devices.begin(), devices.end(), action.device) != devices.end()) continue;
    std::string names;
    for (const auto& d : devices) names += (names.empty() ? "" : ", ") + d;
    out.push_back(base::format(base::Diagnostic{action.where, "action names device '" + action.device + "', which cell '" + cell +
                                                      "' does not have (devices: " +
                                                      (names.empty() ? "none" : names) + ")"}));
  }
  return out;
}

PreparedReload prepare_reload(const json& args, const std::string& cell, const std::vector<std::string>& devices) {
  if (!args.contains("path") || !args["path"].is_string() || (args.contains("text") && !args["text"].is_string())) {
    throw ipc::ControlError("malformed_request", R"(expected {"path": NET, "text": TEXT, "force": BOOL})");
  }
  const std::string path = args["path"];
  const bool force = args.value("force", false);
  net::LoadResult loaded = args.contains("text") ? net::load_net_text(args["text"].get<std::string>(), path) : net::load_net(path);
  if (!loaded.ok()) {
    std::string text = loaded.diagnostics.to_string();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    throw ipc::ControlError("refused", "the new net is invalid; the old net keeps running:\n" + text);
  }
  PreparedReload out;
  out.net = compile(*loaded.net);
  if (auto missing = unknown_devices(*out.net, cell, devices); !missing.empty()) {
    throw ipc::ControlError("refused", join(missing));
  }
  out.identity = NetIdentity{out.net->name, path, net::content_hash(*loaded.net), 0};
  out.analysis = analyse_for_reload(*out.net, RELOAD_MAX_STATES);
  if (!out.analysis.refusals.empty()) {
    if (!force) {
      throw ipc::ControlError("refused", path + ": " + join(out.analysis.refusals) +
                                             "\n(reload with --force to swap it in anyway)");
    }
    out.warnings = out.analysis.refusals;
  }
  return out;
}

}  // namespace cellnet::runtime::detail
