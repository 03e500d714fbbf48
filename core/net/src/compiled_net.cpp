// SPDX-License-Identifier: Apache-2.0
// Turns a flat Net into dense tables (the paper's "tabular form", section 5).
#include "cellnet/net/compiled_net.hpp"

#include <algorithm>
#include <cassert>

#include "cellnet/net/derived_signal.hpp"

namespace cellnet::net {

bool CompiledNet::is_condition_event() const {
  if (std::any_of(capacity.begin(), capacity.end(), [](std::uint32_t c) { return c != 1; })) return false;
  for (const auto* arcs : {&inputs, &outputs, &reads}) {
    for (const auto& list : *arcs) {
      if (std::any_of(list.begin(), list.end(), [](const WeightedPlace& a) { return a.weight != 1; }))
        return false;
    }
  }
  return true;
}

namespace {
template <typename Ids>
std::int64_t index_of(const Ids& ids, const std::string& id) {
  auto it = std::find(ids.begin(), ids.end(), id);
  return it == ids.end() ? -1 : static_cast<std::int64_t>(it - ids.begin());
}

void add_unique(std::vector<TransitionId>& list, TransitionId t) {
  if (list.empty() || list.back() != t) list.push_back(t);
}
}  // namespace

std::int64_t CompiledNet::find_place(const std::string& id) const {
  return index_of(place_ids, id);
}
std::int64_t CompiledNet::find_transition(const std::string& id) const {
  return index_of(transition_ids, id);
}
bool CompiledNet::is_action_alarm(SignalId signal) const {
  const std::string& alarm = signals[signal].name;
  return std::any_of(actions.begin(), actions.end(),
                     [&](const ActionBinding& a) { return a.alarm == alarm; });
}

bool CompiledNet::is_alarm(SignalId signal) const {
  const GateKind kind = signals[signal].kind;
  return kind == GateKind::FAILED || kind == GateKind::TIMEOUT || is_action_alarm(signal);
}

std::int64_t CompiledNet::find_signal(const std::string& signal) const {
  auto it = signal_index.find(signal);
  return it == signal_index.end() ? -1 : static_cast<std::int64_t>(it->second);
}

std::int64_t CompiledNet::find_variable(const std::string& wanted) const {
  std::int64_t found = -1;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const std::string& full = variables[i].name;
    if (full == wanted) return static_cast<std::int64_t>(i);
    const bool suffix = full.size() > wanted.size() && full[full.size() - wanted.size() - 1] == '/' &&
                        full.compare(full.size() - wanted.size(), wanted.size(), wanted) == 0;
    if (!suffix) continue;
    if (found >= 0) return -1;  // ambiguous: the device must qualify it
    found = static_cast<std::int64_t>(i);
  }
  return found;
}

std::shared_ptr<const CompiledNet> compile(const Net& net) {
  return compile(net, net.semantics);
}

std::shared_ptr<const CompiledNet> compile(const Net& net, Semantics semantics) {
  auto out = std::make_shared<CompiledNet>();
  CompiledNet& c = *out;
  c.name = net.name;
  c.file = net.file;
  c.semantics = semantics;
  c.policy = net.policy;
  c.seed = net.seed;
  for (const auto& m : net.macros) c.macros.push_back(m.id);

  std::unordered_map<std::string, PlaceId> place_index;
  const std::size_t np = net.places.size();
  c.place_ids.reserve(np);
  for (const auto& p : net.places) {
    assert(p.subnet.empty() && "compile() takes an expanded net");
    place_index.emplace(p.id, static_cast<PlaceId>(c.place_ids.size()));
    c.place_ids.push_back(p.id);
    c.place_labels.push_back(p.label);
    c.place_position.push_back(p.position);
    c.initial.push_back(p.tokens);
    c.capacity.push_back(semantics == Semantics::PT ? UNBOUNDED : p.capacity);
    c.place_controller.push_back(p.controller);
    c.place_mutex.push_back(p.mutex);
    if (p.action) {
      c.place_action.push_back(static_cast<std::int32_t>(c.actions.size()));
      c.actions.push_back(*p.action);
      // The default alarm uses the qualified place id, so it is named only once the net is flat.
      if (c.actions.back().timeout_s && c.actions.back().alarm.empty())
        c.actions.back().alarm = "timeout:" + p.id;
      c.action_place.push_back(static_cast<PlaceId>(c.place_ids.size() - 1));
    } else {
      c.place_action.push_back(-1);
    }
  }

  auto add_signal = [&](const std::string& name, GateKind kind, PlaceId place) {
    auto [it, fresh] = c.signal_index.emplace(name, static_cast<SignalId>(c.signals.size()));
    if (fresh) c.signals.push_back(SignalInfo{name, kind, place});
    return it->second;
  };
  // External signals in order of first mention, so tables and traces list them as the author wrote them.
  for (const auto& t : net.transitions) {
    for (const auto* gates : {&t.permissive, &t.inhibitive}) {
      for (const auto& g : *gates) {
        auto parsed = parse_gate(g.text);
        if (parsed && parsed->kind == GateKind::SIGNAL) add_signal(parsed->name, GateKind::SIGNAL, 0);
      }
    }
  }
  for (std::size_t a = 0; a < c.actions.size(); ++a) {
    const auto& alarm = c.actions[a].alarm;
    if (!alarm.empty() && alarm.rfind("timeout:", 0) != 0) add_signal(alarm, GateKind::SIGNAL, 0);
  }
  for (std::size_t a = 0; a < c.actions.size(); ++a) {
    const PlaceId p = c.action_place[a];
    for (GateKind kind : {GateKind::DONE, GateKind::FAILED, GateKind::TIMEOUT}) {
      add_signal(std::string(gate_prefix(kind)) + c.place_ids[p], kind, p);
    }
  }

  const std::size_t nt = net.transitions.size();
  c.inputs.resize(nt);
  c.outputs.resize(nt);
  c.reads.resize(nt);
  c.permissive.resize(nt);
  c.inhibitive.resize(nt);
  c.implicit_done.resize(nt);
  c.place_touches.resize(np);
  c.place_consumers.resize(np);
  for (std::size_t ti = 0; ti < nt; ++ti) {
    const Transition& t = net.transitions[ti];
    if (t.id == net.cycle) c.cycle = static_cast<std::int64_t>(ti);
    c.transition_ids.push_back(t.id);
    c.transition_labels.push_back(t.label);
    c.transition_position.push_back(t.position);
    c.priority.push_back(t.priority);
    c.transition_controller.push_back(t.controller);
    auto resolve = [&](const Arc& a) { return WeightedPlace{place_index.at(a.place), a.weight}; };
    for (const auto& a : t.reads) c.reads[ti].push_back(resolve(a));
    for (const auto& a : t.inputs) {
      // A side loop with equal weights only tests the place: treat it as the read arc it is.
      auto same_out = std::find_if(t.outputs.begin(), t.outputs.end(),
                                   [&](const Arc& o) { return o.place == a.place && o.weight == a.weight; });
      if (same_out != t.outputs.end()) {
        c.reads[ti].push_back(resolve(a));
      } else {
        c.inputs[ti].push_back(resolve(a));
      }
    }
    for (const auto& a : t.outputs) {
      auto same_in = std::find_if(t.inputs.begin(), t.inputs.end(),
                                  [&](const Arc& i) { return i.place == a.place && i.weight == a.weight; });
      if (same_in == t.inputs.end()) c.outputs[ti].push_back(resolve(a));
    }
    auto resolve_gate = [&](const GateRef& g) {
      auto parsed = parse_gate(g.text);
      assert(parsed && "compile() takes a validated net");
      if (parsed->kind == GateKind::PLACE) return CompiledGate{GateKind::PLACE, place_index.at(parsed->name)};
      const std::string name = parsed->kind == GateKind::SIGNAL ? parsed->name : g.text;
      return CompiledGate{parsed->kind, c.signal_index.at(name)};
    };
    for (const auto& g : t.permissive) {
      c.permissive[ti].push_back(resolve_gate(g));
      c.implicit_done[ti].push_back(false);
    }
    for (const auto& g : t.inhibitive) c.inhibitive[ti].push_back(resolve_gate(g));
    // The output transitions of an action place wait for its command's end status unless they name a status.
    for (const auto& in : c.inputs[ti]) {
      if (c.place_action[in.place] < 0) continue;
      bool names_status = false;
      for (const auto* gates : {&c.permissive[ti], &c.inhibitive[ti]}) {
        for (const auto& g : *gates) {
          names_status = names_status || (g.kind != GateKind::SIGNAL && g.kind != GateKind::PLACE &&
                                          c.signals[g.index].place == in.place);
        }
      }
      if (!names_status) {
        c.permissive[ti].push_back(
            CompiledGate{GateKind::DONE, c.signal_index.at(std::string("done:") + c.place_ids[in.place])});
        c.implicit_done[ti].push_back(true);
      }
    }
  }

  for (const auto& v : net.variables) {
    const std::int64_t mutex = v.mutex.empty() ? -1 : static_cast<std::int64_t>(place_index.at(v.mutex));
    c.variables.push_back(CompiledVariable{v.name, v.doubles, mutex, v.writer, v.where});
  }
  c.handovers.resize(nt);
  for (std::uint32_t vi = 0; vi < c.variables.size(); ++vi) {
    if (c.variables[vi].mutex_place < 0) continue;
    const auto mutex = static_cast<PlaceId>(c.variables[vi].mutex_place);
    auto has = [mutex](const std::vector<WeightedPlace>& arcs) {
      return std::any_of(arcs.begin(), arcs.end(),
                         [mutex](const WeightedPlace& a) { return a.place == mutex; });
    };
    for (TransitionId t = 0; t < nt; ++t) {
      if (has(c.outputs[t])) c.handovers[t].insert(c.handovers[t].begin(), VariableHandover{vi, -1});
      if (!has(c.inputs[t])) continue;
      // P: the holder is the device of the first action place the transition marks; none marked, none holds.
      std::int32_t action = -1;
      for (const auto& produced : c.outputs[t]) {
        if (c.place_action[produced.place] >= 0) {
          action = c.place_action[produced.place];
          break;
        }
      }
      c.handovers[t].push_back(VariableHandover{vi, action});
    }
  }

  compile_derived(net, c);
  c.signal_touches.resize(c.signals.size());
  for (TransitionId t = 0; t < nt; ++t) {
    c.input_mask.emplace_back(np);
    c.output_mask.emplace_back(np);
    c.read_mask.emplace_back(np);
    for (const auto& a : c.inputs[t]) {
      c.input_mask[t].set(a.place);
      add_unique(c.place_touches[a.place], t);
      add_unique(c.place_consumers[a.place], t);
    }
    for (const auto& a : c.reads[t]) {
      c.read_mask[t].set(a.place);
      add_unique(c.place_touches[a.place], t);
    }
    for (const auto& a : c.outputs[t]) {
      c.output_mask[t].set(a.place);
      // An unbounded output never blocks, so its changes need not re-test the transition.
      if (c.capacity[a.place] != UNBOUNDED) add_unique(c.place_touches[a.place], t);
    }
    for (const auto* gates : {&c.permissive[t], &c.inhibitive[t]}) {
      for (const auto& g : *gates) {
        if (g.kind == GateKind::PLACE) {
          add_unique(c.place_touches[g.index], t);
        } else {
          add_unique(c.signal_touches[g.index], t);
        }
      }
    }
  }
  return out;
}

}  // namespace cellnet::net
