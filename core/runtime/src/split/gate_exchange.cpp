// SPDX-License-Identifier: Apache-2.0
// A split cell's gate messages for one controller (paper Fig. 10, 11).
#include "split/gate_exchange.hpp"

#include <cassert>

#include "cellnet/net/gate.hpp"

namespace cellnet::runtime::detail {

GateExchange::GateExchange(const SplitPlan& plan, std::size_t me, const net::CompiledNet& net,
                           std::unique_ptr<ipc::GateTransport> transport,
                           std::unique_ptr<VariableHandover> variables)
    : transport_(std::move(transport)), variables_(std::move(variables)) {
  bind_gates(plan, me, net);
}

void GateExchange::rebind(const SplitPlan& plan, std::size_t me, const net::CompiledNet& net, const net::Net& whole) {
  bind_gates(plan, me, net);
  if (variables_) variables_->rebind(me, plan.parts.size(), guarded_variables(whole, plan, variables_->table()));
}

void GateExchange::bind_gates(const SplitPlan& plan, std::size_t me, const net::CompiledNet& net) {
  controller_ = plan.parts[me].controller;
  controllers_.clear();
  outgoing_.clear();
  device_signals_.clear();
  incoming_.assign(plan.links.size(), Incoming{});
  for (const auto& part : plan.parts) controllers_.push_back(part.controller);
  for (std::uint32_t i = 0; i < plan.links.size(); ++i) {
    const SplitLink& link = plan.links[i];
    const auto parsed = net::parse_gate(link.gate);
    assert(parsed && "the plan's gates come from a valid net");
    const bool place = parsed->kind == net::GateKind::PLACE;
    if (link.to == me) {
      incoming_[i] = {place, place ? net.find_place(parsed->name) : net.find_signal(link.gate)};
    }
    if (link.from != me) continue;
    if (parsed->kind == net::GateKind::SIGNAL) {
      device_signals_[link.gate].emplace_back(i, link.to);
      continue;
    }
    const std::int64_t index = place ? net.find_place(parsed->name) : net.find_signal(link.gate);
    assert(index >= 0 && "an owner's part has the places and statuses it owns");
    outgoing_.push_back({i, link.to, place, static_cast<std::uint32_t>(index)});
  }
  // A device signal the new plan no longer sends anywhere is forgotten.
  std::erase_if(forwarded_, [this](const auto& f) { return !device_signals_.contains(f.first); });
}

void GateExchange::hold_sends(bool held) {
  const bool released = held_ && !held;
  held_ = held;
  if (released) send_all_again();
}

void GateExchange::send_all_again() {
  for (auto& o : outgoing_) o.last = -1;
  for (const auto& [name, value] : forwarded_) {
    for (const auto& [link, to] : device_signals_.at(name)) transport_->send(to, {link, value ? 1U : 0U});
  }
  backlogged_ = !transport_->flush();
}

std::vector<std::string> GateExchange::take_rejoined() {
  std::vector<std::string> names;
  // A controller back after it was lost may have missed what we sent meanwhile: it gets every value again
  // (a gate message carries a value, not a change, so one it had already is applied to no effect).
  for (const std::size_t back : transport_->take_rejoined()) {
    names.push_back(controllers_.at(back));
    for (auto& o : outgoing_) {
      if (o.to == back) o.last = -1;
    }
    for (const auto& [name, value] : forwarded_) {
      for (const auto& [link, to] : device_signals_.at(name)) {
        if (to == back) transport_->send(to, {link, value ? 1U : 0U});
      }
    }
  }
  return names;
}

void GateExchange::publish(const engine::Engine& engine) {
  for (auto& o : outgoing_) {
    if (held_) break;
    const int value = o.place ? (engine.marking()[o.index] > 0 ? 1 : 0) : (engine.signal(o.index) ? 1 : 0);
    if (value == o.last) continue;
    o.last = value;
    transport_->send(o.to, {o.link, static_cast<std::uint32_t>(value)});
  }
  backlogged_ = !transport_->flush();
}

bool GateExchange::forward_device_signal(const std::string& name, bool value) {
  const auto it = device_signals_.find(name);
  if (it == device_signals_.end()) return false;
  forwarded_[name] = value;
  if (held_) return true;  // sent with every other gate on release
  for (const auto& [link, to] : it->second) transport_->send(to, {link, value ? 1U : 0U});
  backlogged_ = !transport_->flush();
  return true;
}

void GateExchange::release_variable(int cell) {
  if (!variables_) return;
  for (const auto& [to, update] : variables_->release(cell)) transport_->send(to, update);
  backlogged_ = !transport_->flush();
}

std::size_t GateExchange::apply(engine::Engine& engine) {
  std::size_t applied = 0;
  ipc::GateUpdate update;
  std::vector<VariableHandover::Message> forward;
  while (transport_->receive(update)) {
    ++applied;
    if (variables_ && variables_->take(update, forward)) {
      // Passed on before anything this controller sends after it (the owner's gates that let others take it).
      for (const auto& [to, word] : forward) transport_->send(to, word);
      forward.clear();
      continue;
    }
    if (update.link >= incoming_.size() || incoming_[update.link].index < 0) continue;
    const Incoming& in = incoming_[update.link];
    if (in.place) {
      engine.set_mirror(static_cast<net::PlaceId>(in.index), update.value);
    } else {
      engine.set_signal(static_cast<net::SignalId>(in.index), update.value != 0);
    }
  }
  return applied;
}

}  // namespace cellnet::runtime::detail
