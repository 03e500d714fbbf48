// SPDX-License-Identifier: Apache-2.0
// A reload: prepared (loaded, checked, analysed) on the control thread, swapped in on the engine thread.
#include "supervisor/reload.hpp"

#include <cassert>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/base/hash.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cellnet/net/condition.hpp"
#include "cellnet/net/load.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

}  // namespace

ReloadRequest read_reload_request(const json& args) {
  if (!args.contains("path") || !args["path"].is_string() || (args.contains("text") && !args["text"].is_string())) {
    throw ipc::ControlError("malformed_request", R"(expected {"path": NET, "text": TEXT, "force": BOOL})");
  }
  const std::string path = args["path"];
  net::LoadResult loaded = args.contains("text") ? net::load_net_text(args["text"].get<std::string>(), path) : net::load_net(path);
  if (!loaded.ok()) {
    std::string text = base::format_compiler_style(loaded.diagnostics);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    throw ipc::ControlError("refused", "the new net is invalid; the old net keeps running:\n" + text);
  }
  return {std::move(*loaded.net), path, args.value("force", false)};
}

PreparedReload prepare_reload(const ReloadRequest& request, const net::Net& runs, const std::string& cell,
                              const std::vector<std::string>& devices) {
  PreparedReload out;
  out.net = compile(runs);
  if (auto missing = unknown_devices(*out.net, cell, devices); !missing.empty()) {
    throw ipc::ControlError("refused", join(missing));
  }
  out.identity = NetIdentity{out.net->name, request.path, net::content_hash(runs), 0};
  const auto whole = &runs == &request.net ? out.net : compile(request.net);
  base::Diagnostics unbound;  // none: load_net bound every property already
  out.analysis = analyse_for_reload(*whole, RELOAD_MAX_STATES, net::bind_properties(request.net, *whole, unbound));
  if (!out.analysis.refusals.empty()) {
    if (!request.force) {
      throw ipc::ControlError("refused", base::format_compiler_style({{request.path}, join(out.analysis.refusals)}) +
                                             "\n(reload with --force to swap it in anyway)");
    }
    out.warnings = out.analysis.refusals;
  }
  return out;
}

PreparedReload prepare_reload(const json& args, const std::string& cell, const std::vector<std::string>& devices) {
  const ReloadRequest request = read_reload_request(args);
  return prepare_reload(request, request.net, cell, devices);
}

std::string swap_refusals(const Cell& cell, const PreparedReload& prepared) {
  auto refusals = reload_refusals(*cell.engine, *prepared.net);
  for (auto& r : cell.variables->refusals(*prepared.net, cell.config.devices, cell.config.cell)) refusals.push_back(std::move(r));
  if (refusals.empty()) return {};
  std::string text;
  for (const auto& r : refusals) {
    text += (text.empty() ? "" : "\n") + base::format_compiler_style({{prepared.identity.file}, r});
  }
  return text + "\n(the old net keeps running)";
}

json swap_net(Cell& cell, const PreparedReload& prepared) {
  if (std::string refused = swap_refusals(cell, prepared); !refused.empty()) {
    throw ipc::ControlError("refused", refused);
  }
  // Commands in flight keep their ids; they now belong to the new net's place of the same name.
  auto next = std::make_unique<engine::Engine>(prepared.net, *cell.engine);
  const NetIdentity old = cell.identity;
  // The old net's last changes go to its journal, in its own terms, before the new net's journal begins.
  cell.journal.write_changes(*cell.engine, cell.alarms);
  cell.router->rebind(*next);
  cell.engine = std::move(next);
  cell.net = prepared.net;
  if (const std::string cycle = cycle_of(*cell.net); cycle != cell.statistics.cycle()) cell.statistics.set_cycle(cycle);
  cell.statistics.use_net(*cell.net);
  cell.identity = prepared.identity;
  cell.identity.generation = old.generation + 1;
  std::string error;
  const bool defined = cell.variables->define(*cell.net, error);  // refused above when they could not be
  assert(defined);
  (void)defined;
  cell.journal.restart(cell.net, *cell.engine, cell.clock);
  const NetIdentity& now = cell.identity;
  cell.trace->write(TraceKind::RELOAD, static_cast<std::uint32_t>(now.generation),
                    {old.hash, now.hash, cell.net->place_count(), cell.net->transition_count()});
  cell.log.line() << "RELOAD generation " << now.generation << ": net " << old.name << " (" << base::to_hex(old.hash)
                  << ") -> " << now.name << " (" << base::to_hex(now.hash) << ") from " << now.file << "\n";
  return json{{"generation", now.generation},
              {"old", {{"name", old.name}, {"hash", base::to_hex(old.hash)}}},
              {"new", {{"name", now.name}, {"hash", base::to_hex(now.hash)}, {"file", now.file}}},
              {"states", prepared.analysis.states},
              {"partial", prepared.analysis.partial},
              {"warnings", prepared.warnings}};
}

}  // namespace cellnet::runtime::detail
