// SPDX-License-Identifier: Apache-2.0
// Decomposition of a net by controller (paper section 3, Fig. 11).
//
// The paper's procedure for a shared transition t: add a place in parallel to t's input, add transitions at
// the input and output of the two places (the new place's input transition is a source transition), and let
// each place send internal gate signals to the other's transitions while it holds a token. Generalised to
// any number of controllers, with a leader L (owns the commit) and followers f:
//
//   offer_f:    I_f -> ready_f        permissive place:(L's inputs)  inhibitive place:ack_f
//   offer_f also waits for t's own place gates (the leader's commit needs them)
//   withdraw_f: ready_f -> I_f        inhibitive place:committed, place:(L's inputs)   (L went another way)
//   withdraw_f_k: ready_f -> I_f      inhibitive place:committed, the k-th place gate of t negated
//                                     (the gate went against the commit while L's inputs stay marked)
//   t (commit): I_L -> O_L+committed  permissive place:ready_f ...   inhibitive place:ack_f, place:(f's outputs)
//   take_f:     ready_f -> O_f+ack_f  permissive place:committed
//   clear:      committed -> .        permissive place:ack_f for every f
//   reset_f:    ack_f -> .            inhibitive place:committed
//
// A follower with no input place has no ready place: its take is a source transition. `committed` and the
// acks make each round happen once: no second commit before every follower has reset, no second take
// before the leader has cleared. Whether the result behaves like the original is not assumed: `cellnet
// analyze --composed` checks it (composition.hpp).
#include "cellnet/analysis/decomposition.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "cellnet/net/gate.hpp"

namespace cellnet::analysis {
namespace {

std::vector<net::GateRef> place_gates(const std::vector<std::string>& places, const base::SourceLocation& where) {
  std::vector<net::GateRef> out;
  for (const auto& p : places) out.push_back({"place:" + p, where});
  return out;
}

std::vector<net::Arc> arcs_to(const std::vector<std::string>& places, const base::SourceLocation& where) {
  std::vector<net::Arc> out;
  for (const auto& p : places) out.push_back({p, 1, where});
  return out;
}

void append(std::vector<net::GateRef>& to, const std::vector<net::GateRef>& more) { to.insert(to.end(), more.begin(), more.end()); }

/// A `place:` gate: the marking decides it, so a follower can wait for it to change (a signal is the environment's).
bool is_place_gate(const net::GateRef& g) {
  auto parsed = net::parse_gate(g.text);
  return parsed && parsed->kind == net::GateKind::PLACE;
}

class Splitter {
 public:
  explicit Splitter(const net::Net& net) : net_(net) {}

  DecomposeResult run() {
    DecomposeResult result;
    for (const auto& p : net_.places) {
      if (p.controller.empty()) {
        diag_.error(p.where, "place '" + p.id + "' has no controller; tag it (controller: NAME) to split the net");
        continue;
      }
      owner_[p.id] = p.controller;
      note_controller(p.controller);
      place_by_id_[p.id] = &p;
    }
    for (const auto& t : net_.transitions) {
      if (!t.controller.empty()) note_controller(t.controller);
    }
    if (!diag_.ok()) {
      result.diagnostics = diag_;
      return result;
    }
    out_.controllers = controllers_;
    for (const auto& c : controllers_) {
      net::Net part;
      part.name = net_.name + "." + c;
      part.semantics = net_.semantics;
      part.semantics_given = true;
      part.policy = net_.policy;
      part.seed = net_.seed;
      part.where = net_.where;
      parts_[c] = part;
    }
    for (const auto& p : net_.places) parts_[p.controller].places.push_back(p);
    for (const auto& t : net_.transitions) split(t);
    if (!diag_.ok()) {
      result.diagnostics = diag_;
      return result;
    }
    for (const auto& c : controllers_) {
      add_mirrors(c);
      out_.parts.push_back(std::move(parts_[c]));
    }
    result.decomposition = std::move(out_);
    return result;
  }

 private:
  void note_controller(const std::string& c) {
    if (std::find(controllers_.begin(), controllers_.end(), c) == controllers_.end()) controllers_.push_back(c);
  }

  /// The controllers a transition's arcs reach, in the net's controller order.
  std::vector<std::string> reached(const net::Transition& t) const {
    std::set<std::string> seen;
    for (const auto* arcs : {&t.inputs, &t.outputs, &t.reads}) {
      for (const auto& a : *arcs) seen.insert(owner_.at(a.place));
    }
    std::vector<std::string> out;
    for (const auto& c : controllers_) {
      if (seen.count(c) != 0) out.push_back(c);
    }
    return out;
  }

  void split(const net::Transition& t) {
    const auto cs = reached(t);
    if (cs.empty()) {
      if (t.controller.empty()) {
        diag_.error(t.where, "transition '" + t.id + "' has no arcs and no controller; tag it (controller: NAME)");
        return;
      }
      parts_[t.controller].transitions.push_back(t);
      return;
    }
    if (cs.size() == 1) {
      net::Transition local = t;
      local.controller = cs.front();
      parts_[cs.front()].transitions.push_back(std::move(local));
      return;
    }
    split_shared(t, cs);
  }

  std::string leader_of(const net::Transition& t, const std::vector<std::string>& cs) const {
    auto has_input_in = [&](const std::string& c) {
      return std::any_of(t.inputs.begin(), t.inputs.end(), [&](const net::Arc& a) { return owner_.at(a.place) == c; });
    };
    if (!t.controller.empty() && std::find(cs.begin(), cs.end(), t.controller) != cs.end() &&
        (has_input_in(t.controller) || t.inputs.empty())) {
      return t.controller;
    }
    if (!t.inputs.empty()) return owner_.at(t.inputs.front().place);
    return cs.front();
  }

  /// A new element id for shared transition t; refused when the net already uses it.
  std::string fresh(const net::Transition& t, const std::string& suffix) {
    std::string id = t.id + "/" + suffix;
    if (place_by_id_.count(id) != 0 || net_.find_transition(id) != nullptr) {
      diag_.error(t.where, "cannot split shared transition '" + t.id + "': the net already has an element '" + id + "'");
    }
    return id;
  }

  net::Place aux_place(const std::string& id, const std::string& controller, const std::string& label, SharedSplit& rec,
                  const base::SourceLocation& where) {
    net::Place p;
    p.id = id;
    p.label = label;
    p.controller = controller;
    p.where = where;
    owner_[id] = controller;
    rec.added_places.push_back(id);
    out_.auxiliary.push_back(id);
    return p;
  }

  net::Transition aux_transition(const net::Transition& t, const std::string& id, const std::string& controller,
                            const std::string& label, SharedSplit& rec) {
    net::Transition n;
    n.id = id;
    n.label = label;
    n.controller = controller;
    n.priority = t.priority;
    n.where = t.where;
    rec.added_transitions.push_back(id);
    return n;
  }

  void split_shared(const net::Transition& t, const std::vector<std::string>& cs) {
    const std::string leader = leader_of(t, cs);
    SharedSplit rec;
    rec.transition = t.id;
    rec.leader = leader;
    const bool pt = net_.semantics == net::Semantics::PT;
    const base::SourceLocation& at = t.where;

    auto in_controller = [&](const std::vector<net::Arc>& arcs, const std::string& c) {
      std::vector<std::string> out;
      for (const auto& a : arcs) {
        if (owner_.at(a.place) == c) out.push_back(a.place);
      }
      return out;
    };
    const auto leader_inputs = in_controller(t.inputs, leader);
    std::vector<std::string> leader_ready = leader_inputs;
    for (const auto& r : in_controller(t.reads, leader)) leader_ready.push_back(r);

    // Status gates of a follower's input place travel with the transition that consumes that place.
    auto status_place = [](const net::GateRef& g) -> std::string {
      auto parsed = net::parse_gate(g.text);
      if (!parsed || parsed->kind == net::GateKind::SIGNAL || parsed->kind == net::GateKind::PLACE) return {};
      return parsed->name;
    };

    const std::string committed = fresh(t, "committed");
    net::Transition commit = t;
    commit.controller = leader;
    commit.inputs.clear();
    commit.outputs.clear();
    commit.reads.clear();
    commit.permissive.clear();
    commit.inhibitive.clear();
    for (const auto& a : t.inputs) {
      if (owner_.at(a.place) == leader) commit.inputs.push_back(a);
    }
    for (const auto& a : t.outputs) {
      if (owner_.at(a.place) == leader) commit.outputs.push_back(a);
    }
    for (const auto& a : t.reads) {
      if (owner_.at(a.place) == leader) commit.reads.push_back(a);
    }
    // Said as gates, not left to the ce rule, so a waiting second round is no contact (and pt nets need them).
    commit.outputs.push_back({committed, 1, at});
    commit.inhibitive.push_back({"place:" + committed, at});

    std::map<std::string, net::Transition> offers;
    for (const auto& f : cs) {
      if (f == leader) continue;
      rec.followers.push_back(f);
      const auto f_inputs = in_controller(t.inputs, f);
      const auto f_reads = in_controller(t.reads, f);
      const auto f_outputs = in_controller(t.outputs, f);
      const std::string ack = fresh(t, "ack_" + f);
      parts_[f].places.push_back(aux_place(ack, f, "Took its part of '" + t.id + "'", rec, at));
      commit.inhibitive.push_back({"place:" + ack, at});
      if (!pt) {
        // The leader cannot see a follower's capacity, only whether its outputs are marked.
        for (const auto& o : f_outputs) {
          if (std::find(f_inputs.begin(), f_inputs.end(), o) != f_inputs.end()) continue;
          if (place_by_id_.at(o)->capacity != 1) {
            diag_.error(at, "cannot split shared transition '" + t.id + "': output place '" + o + "' of controller '" +
                                f + "' has capacity " + std::to_string(place_by_id_.at(o)->capacity) +
                                ", and another controller can only test it for a token");
          }
          commit.inhibitive.push_back({"place:" + o, at});
        }
      }

      net::Transition take = aux_transition(t, fresh(t, "take_" + f), f, "Take " + f + "'s part of '" + t.id + "'", rec);
      take.outputs = arcs_to(f_outputs, at);
      take.outputs.push_back({ack, 1, at});
      take.permissive = place_gates({committed}, at);
      take.inhibitive = place_gates({ack}, at);

      if (!f_inputs.empty() || !f_reads.empty()) {
        const std::string ready = fresh(t, "ready_" + f);
        parts_[f].places.push_back(aux_place(ready, f, f + " ready for '" + t.id + "'", rec, at));
        commit.permissive.push_back({"place:" + ready, at});
        take.inputs.push_back({ready, 1, at});

        net::Transition offer = aux_transition(t, fresh(t, "offer_" + f), f, f + " offers '" + t.id + "'", rec);
        offer.inputs = arcs_to(f_inputs, at);
        offer.reads = arcs_to(f_reads, at);
        offer.outputs = {{ready, 1, at}};
        offer.permissive = place_gates(leader_ready, at);
        offer.inhibitive = place_gates({ack, ready}, at);
        for (const auto& g : t.permissive) {
          if (is_place_gate(g)) offer.permissive.push_back(g);
        }
        for (const auto& g : t.inhibitive) {
          if (is_place_gate(g)) offer.inhibitive.push_back(g);
        }
        offers[f] = std::move(offer);

        // The leader went another way (its inputs are gone, nothing committed): give the inputs back.
        std::size_t withdrawals = 0;
        net::Transition withdraw = aux_transition(t, fresh(t, "withdraw_" + f), f, f + " withdraws from '" + t.id + "'", rec);
        withdraw.inputs = {{ready, 1, at}};
        withdraw.outputs = arcs_to(f_inputs, at);
        withdraw.inhibitive = place_gates({committed}, at);
        append(withdraw.inhibitive, place_gates(leader_inputs, at));
        parts_[f].transitions.push_back(withdraw);
        // Or a place gate of the commit says no while the leader's inputs stay marked: without these the
        // offered tokens could wait forever (map_lock of the carrying net offered `location_free` and then
        // `track_subgoal` went out). One per gate, since a transition's gates are a conjunction.
        withdraw.inhibitive = place_gates({committed}, at);
        for (const auto* list : {&t.permissive, &t.inhibitive}) {
          for (const auto& g : *list) {
            if (!is_place_gate(g)) continue;
            net::Transition unless = withdraw;
            unless.id = fresh(t, "withdraw_" + f + "_" + std::to_string(++withdrawals));
            rec.added_transitions.push_back(unless.id);
            (list == &t.permissive ? unless.inhibitive : unless.permissive).push_back(g);
            parts_[f].transitions.push_back(std::move(unless));
          }
        }
      }
      parts_[f].transitions.push_back(std::move(take));

      net::Transition reset = aux_transition(t, fresh(t, "reset_" + f), f, f + " ready for the next '" + t.id + "'", rec);
      reset.inputs = {{ack, 1, at}};
      reset.inhibitive = place_gates({committed}, at);
      parts_[f].transitions.push_back(std::move(reset));
    }

    for (const auto* list : {&t.permissive, &t.inhibitive}) {
      const bool permissive = list == &t.permissive;
      for (const auto& g : *list) {
        const std::string p = status_place(g);
        auto owner = p.empty() ? owner_.end() : owner_.find(p);
        const bool follower_input = owner != owner_.end() && owner->second != leader &&
                                    std::any_of(t.inputs.begin(), t.inputs.end(), [&](const net::Arc& a) { return a.place == p; });
        net::Transition& target = follower_input ? offers.at(owner->second) : commit;
        (permissive ? target.permissive : target.inhibitive).push_back(g);
      }
    }
    for (auto& [f, offer] : offers) parts_[f].transitions.push_back(std::move(offer));

    parts_[leader].places.push_back(aux_place(committed, leader, "'" + t.id + "' committed by " + leader, rec, at));
    parts_[leader].transitions.push_back(std::move(commit));
    net::Transition clear = aux_transition(t, fresh(t, "clear"), leader, "Every controller took its part of '" + t.id + "'", rec);
    clear.inputs = {{committed, 1, at}};
    for (const auto& f : rec.followers) clear.permissive.push_back({"place:" + t.id + "/ack_" + f, at});
    parts_[leader].transitions.push_back(std::move(clear));
    out_.shared.push_back(std::move(rec));
  }

  /// Adds the foreign places part c's gates read, as mirrors, and records each crossing gate.
  void add_mirrors(const std::string& c) {
    net::Net& part = parts_[c];
    std::set<std::string> mirrored;
    for (const auto& t : part.transitions) {
      for (const auto* list : {&t.permissive, &t.inhibitive}) {
        for (const auto& g : *list) {
          auto parsed = net::parse_gate(g.text);
          if (!parsed || parsed->kind == net::GateKind::SIGNAL) continue;
          auto owner = owner_.find(parsed->name);
          if (owner == owner_.end() || owner->second == c) continue;
          const bool listed = std::any_of(out_.gates.begin(), out_.gates.end(),
                                          [&](const GateLink& l) { return l.gate == g.text && l.to == c; });
          if (!listed) out_.gates.push_back({g.text, parsed->name, owner->second, c});
          if (!mirrored.insert(parsed->name).second) continue;
          net::Place mirror;
          if (auto it = place_by_id_.find(parsed->name); it != place_by_id_.end()) {
            mirror = *it->second;
            // The owner sends the command; a mirror keeps its action only so that status gates name one.
            if (parsed->kind == net::GateKind::PLACE && !mirrored_status(part, parsed->name)) mirror.action.reset();
          } else {
            mirror.id = parsed->name;
            mirror.where = t.where;
          }
          mirror.controller = owner->second;
          if (mirror.label.empty()) mirror.label = "Mirror of " + owner->second + "'s place";
          part.places.push_back(std::move(mirror));
        }
      }
    }
  }

  static bool mirrored_status(const net::Net& part, const std::string& place) {
    for (const auto& t : part.transitions) {
      for (const auto* list : {&t.permissive, &t.inhibitive}) {
        for (const auto& g : *list) {
          auto parsed = net::parse_gate(g.text);
          if (parsed && parsed->kind != net::GateKind::SIGNAL && parsed->kind != net::GateKind::PLACE && parsed->name == place) {
            return true;
          }
        }
      }
    }
    return false;
  }

  const net::Net& net_;
  base::Diagnostics diag_;
  std::vector<std::string> controllers_;
  std::map<std::string, std::string> owner_;
  std::map<std::string, const net::Place*> place_by_id_;
  std::map<std::string, net::Net> parts_;
  Decomposition out_;
};

}  // namespace

DecomposeResult decompose(const net::Net& net) { return Splitter(net).run(); }

bool is_mirror(const net::Place& place, const std::string& controller) { return place.controller != controller; }

}  // namespace cellnet::analysis
