// SPDX-License-Identifier: Apache-2.0
// One controller's phases of a split cell's reload: prepared off the engine thread, the rest between two cycles.
#include "supervisor/part_reload.hpp"

#include <utility>

#include "cellnet/ipc/control_socket.hpp"

namespace cellnet::runtime::detail {

using nlohmann::json;

json PartReload::prepare(const json& args) {
  const ReloadRequest request = read_reload_request(args);
  // Split the way the launcher and every other part split it: the whole cell's name and devices.
  CellConfig whole_config = cell_.config;
  whole_config.cell = cell_.part->cell;
  whole_config.devices = cell_.part->cell_devices;
  const SplitPlanResult split = plan_split(whole_config, request.net);
  if (!split.plan) {
    std::string text;
    for (const auto& e : split.errors) text += (text.empty() ? "" : "\n") + e;
    throw ipc::ControlError("refused", "the new net cannot be split by controller:\n" + text);
  }
  const int me = split.plan->find(cell_.part->controller);
  if (me < 0) {
    throw ipc::ControlError("refused", request.path + ": the new net has no controller '" + cell_.part->controller +
                                           "' (its places' `controller` tags name the parts)");
  }
  auto next = std::make_shared<Pending>();
  next->plan = *split.plan;
  next->me = static_cast<std::size_t>(me);
  next->whole = compile(request.net);
  next->net = request.net;
  next->prepared =
      prepare_reload(request, next->plan.parts[next->me].net, cell_.config.cell, cell_.device_names());
  const PreparedReload& prepared = next->prepared;
  json answer{{"controller", cell_.part->controller},
              {"states", prepared.analysis.states},
              {"partial", prepared.analysis.partial},
              {"warnings", prepared.warnings}};
  std::lock_guard lock(mutex_);
  pending_ = std::move(next);
  return answer;
}

const PartReload::Pending& PartReload::pending() const {
  std::lock_guard lock(mutex_);
  if (!pending_) throw ipc::ControlError("refused", "no reload of the split cell is prepared here");
  return *pending_;
}

json PartReload::hold() {
  cell_.reload_held = true;
  cell_.gates->hold_sends(true);
  return census();
}

json PartReload::census() const {
  const GateSeam& gates = *cell_.gates;
  return {{"sent", gates.sent()},
          {"received", gates.received()},
          {"pending", gates.pending()},
          {"backlogged", gates.backlogged()}};
}

json PartReload::check() const {
  if (std::string refused = swap_refusals(cell_, pending().prepared); !refused.empty()) {
    throw ipc::ControlError("refused", refused);
  }
  return {{"ok", true}};
}

json PartReload::commit() {
  const Pending& next = pending();
  write_outbox_();  // the old engine's events name the old net's places
  const auto declared = cell_.whole;
  cell_.variables->declare(next.whole);  // the variables the new part's firings hand over
  json answer;
  try {
    answer = swap_net(cell_, next.prepared);
  } catch (...) {
    cell_.variables->declare(declared);  // check() passed while held, so this is a part that changed since
    throw;
  }
  cell_.whole = next.whole;
  cell_.gates->rebind(next.plan, next.me, *cell_.net, next.net);
  std::lock_guard lock(mutex_);
  pending_.reset();
  return answer;
}

json PartReload::send() {
  cell_.gates->hold_sends(false);
  return census();
}

json PartReload::release() {
  cell_.reload_held = false;
  return {{"released", cell_.config.cell}};
}

json PartReload::abort() {
  {
    std::lock_guard lock(mutex_);
    pending_.reset();
  }
  cell_.gates->hold_sends(false);
  cell_.reload_held = false;
  return {{"called_off", cell_.config.cell}};
}

}  // namespace cellnet::runtime::detail
