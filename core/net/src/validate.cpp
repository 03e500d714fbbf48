// SPDX-License-Identifier: Apache-2.0
// Checks one net on its own: ids, references, weights, capacities and gates (DESIGN.md "Semantics").
#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "cellnet/net/gate.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/base/suggest.hpp"
#include "cellnet/net/validate.hpp"

namespace cellnet::net {
namespace {

bool valid_id(const std::string& id) {
  if (id.empty()) return false;
  return std::none_of(id.begin(), id.end(), [](char c) {
    return c == ':' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '"';
  });
}

class Validator {
 public:
  Validator(const Net& net, base::Diagnostics& diag) : net_(net), diag_(diag) {}

  void run() {
    for (const auto& p : net_.places) check_place(p);
    std::set<std::string> transition_ids;
    for (const auto& t : net_.transitions) {
      if (!valid_id(t.id)) {
        diag_.error(t.where, "transition id '" + t.id + "' must be non-empty and hold no ':', quote or space");
      } else if (auto [it, fresh] = first_transition_.emplace(t.id, &t); !fresh) {
        diag_.error(t.where, "duplicate transition id '" + t.id + "' (first defined at line " +
                                 std::to_string(it->second->where.line) + ")");
      }
      check_transition(t);
    }
    if (net_.interface) check_interface(*net_.interface);
    check_cycle();
    std::map<std::string, const SharedVariable*> variables;
    for (const auto& v : net_.variables) {
      check_variable(v);
      if (auto [it, fresh] = variables.emplace(v.name, &v); !fresh) {
        diag_.error(v.where, "duplicate shared variable '" + v.name + "' (first declared at line " +
                                 std::to_string(it->second->where.line) + ")");
      }
    }
  }

 private:
  void check_place(const Place& p) {
    if (!valid_id(p.id)) {
      diag_.error(p.where, "place id '" + p.id + "' must be non-empty and hold no ':', quote or space");
      return;
    }
    if (auto [it, fresh] = first_place_.emplace(p.id, &p); !fresh) {
      diag_.error(p.where, "duplicate place id '" + p.id + "' (first defined at line " +
                               std::to_string(it->second->where.line) + ")");
      return;
    }
    if (p.capacity == 0) diag_.error(p.where, "place '" + p.id + "' has capacity 0; a place holds at least 1");
    if (net_.semantics == Semantics::CE && p.tokens > p.capacity) {
      diag_.error(p.where, "place '" + p.id + "' starts with " + std::to_string(p.tokens) +
                               " tokens, above its capacity " + std::to_string(p.capacity));
    }
    if (p.action && p.capacity != 1) {
      diag_.error(p.where, "action place '" + p.id + "' must be a condition (capacity 1): one command at a time");
    }
    if (!p.subnet.empty() && p.action) {
      diag_.error(p.where, "macro place '" + p.id + "' cannot also carry an action; bind the action in its subnet");
    }
  }

  const Place* place_ref(const std::string& id, const base::SourceLocation& where, const std::string& role) {
    auto it = first_place_.find(id);
    if (it != first_place_.end()) return it->second;
    std::vector<std::string> names;
    names.reserve(first_place_.size());
    for (const auto& kv : first_place_) names.push_back(kv.first);
    diag_.error(where, role + " '" + id + "' is not a place of this net" + base::did_you_mean(id, names));
    return nullptr;
  }

  void check_arcs(const Transition& t, const std::vector<Arc>& arcs, const std::string& role) {
    std::set<std::string> seen;
    for (const auto& arc : arcs) {
      place_ref(arc.place, arc.where, "transition '" + t.id + "' " + role);
      if (!seen.insert(arc.place).second) {
        diag_.error(arc.where, "transition '" + t.id + "' lists " + role + " '" + arc.place +
                                   "' twice; give one arc a weight instead");
      }
      if (arc.weight == 0) {
        diag_.error(arc.where, "arc weight 0 on transition '" + t.id + "' " + role + " '" + arc.place +
                                   "'; weights are at least 1");
      } else if (net_.semantics == Semantics::CE && arc.weight != 1) {
        diag_.error(arc.where, "arc weight " + std::to_string(arc.weight) + " on transition '" + t.id + "' " +
                                   role + " '" + arc.place +
                                   "': a ce net has weights 1 only (use `semantics: pt` for weighted arcs)");
      }
    }
  }

  void check_transition(const Transition& t) {
    check_arcs(t, t.inputs, "input");
    check_arcs(t, t.outputs, "output");
    check_arcs(t, t.reads, "read arc");
    for (const auto& in : t.inputs) {
      for (const auto& out : t.outputs) {
        if (in.place == out.place && net_.semantics == Semantics::CE) {
          diag_.error(out.where, "place '" + in.place + "' is both input and output of transition '" + t.id +
                                     "'; in a ce net declare it under `read:` if it is tested, not consumed");
        }
      }
      for (const auto& r : t.reads) {
        if (in.place == r.place) {
          diag_.error(r.where, "place '" + r.place + "' is both a read arc and an input of transition '" + t.id + "'");
        }
      }
    }
    for (const auto& out : t.outputs) {
      for (const auto& r : t.reads) {
        if (out.place == r.place) {
          diag_.error(r.where, "place '" + r.place + "' is both a read arc and an output of transition '" + t.id + "'");
        }
      }
    }
    for (const auto& r : t.reads) {
      const Place* p = first_place_.count(r.place) ? first_place_.at(r.place) : nullptr;
      if (p && !p->subnet.empty()) {
        diag_.error(r.where, "read arc on macro place '" + r.place + "'; read a place of its subnet instead");
      }
    }
    for (const auto& g : t.permissive) check_gate(t, g, "permissive");
    for (const auto& g : t.inhibitive) check_gate(t, g, "inhibitive");
  }

  void check_gate(const Transition& t, const GateRef& g, const std::string& role) {
    auto parsed = parse_gate(g.text);
    if (!parsed) {
      diag_.error(g.where, role + " gate '" + g.text + "' of transition '" + t.id +
                               "' is not a signal name (letters, digits and _ joined by '.', '/' or '-', "
                               "optionally after place:, done:, failed: or timeout:)");
      return;
    }
    if (parsed->kind == GateKind::SIGNAL) return;
    // `place:M/P` (or `done:M/P`, ...) names place P of macro M's subnet: it exists only once M is
    // expanded, so it is checked by the validation load_net runs on the expanded net.
    if (const auto slash = parsed->name.find('/'); slash != std::string::npos) {
      const auto macro = first_place_.find(parsed->name.substr(0, slash));
      if (macro != first_place_.end() && !macro->second->subnet.empty()) return;
    }
    const Place* p = place_ref(parsed->name, g.where, role + " gate '" + g.text + "': place");
    if (!p) return;
    if (parsed->kind == GateKind::PLACE && !p->subnet.empty()) {
      diag_.error(g.where, "gate '" + g.text + "' names macro place '" + p->id +
                               "'; name a place of its subnet (" + p->id + "/...)");
    }
    if (parsed->kind != GateKind::PLACE && !p->action) {
      diag_.error(g.where, "gate '" + g.text + "' needs '" + p->id + "' to be an action place (it has no `action`)");
    }
  }

  void check_variable(const SharedVariable& v) {
    const bool name_ok = !v.name.empty() && std::all_of(v.name.begin(), v.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '/' || c == '-' || c == '.';
    });
    if (!name_ok) {
      diag_.error(v.where, "shared variable name '" + v.name + "' must be letters, digits, '_', '-', '.' or '/'");
    }
    if (v.name.size() > MAX_VARIABLE_NAME) {
      diag_.error(v.where, "shared variable name '" + v.name + "' is longer than " +
                               std::to_string(MAX_VARIABLE_NAME) + " characters (qualified by its macro places)");
    }
    if (v.doubles == 0 || v.doubles > MAX_VARIABLE_DOUBLES) {
      diag_.error(v.where, "shared variable '" + v.name + "' holds " + std::to_string(v.doubles) +
                               " doubles; a variable holds 1 to " + std::to_string(MAX_VARIABLE_DOUBLES));
    }
    if (v.mutex.empty()) return;
    const Place* p = place_ref(v.mutex, v.where, "shared variable '" + v.name + "': mutex");
    if (p && !p->mutex) {
      diag_.error(v.where, "place '" + v.mutex + "' guards shared variable '" + v.name +
                               "' but is not declared `mutex: true`");
    }
  }

  /// `cycle:` names a transition of the whole net; one inside a macro place exists only once it is expanded.
  void check_cycle() {
    if (net_.cycle.empty()) return;
    if (net_.interface) {
      diag_.error(net_.cycle_where, "`cycle` belongs to the top-level net, not to a subnet");
      return;
    }
    const bool expanded = std::none_of(net_.places.begin(), net_.places.end(),
                                       [](const Place& p) { return !p.subnet.empty(); });
    if (!expanded || first_transition_.count(net_.cycle) > 0) return;
    std::vector<std::string> names;
    for (const auto& t : net_.transitions) names.push_back(t.id);
    diag_.error(net_.cycle_where,
                "`cycle` names '" + net_.cycle + "', which is not a transition of this net" + base::did_you_mean(net_.cycle, names));
  }

  void check_interface(const Interface& iface) {
    for (const auto& id : iface.entry) place_ref(id, iface.where, "interface entry");
    for (const auto& id : iface.exit) place_ref(id, iface.where, "interface exit");
  }

  const Net& net_;
  base::Diagnostics& diag_;
  std::map<std::string, const Place*> first_place_;
  std::map<std::string, const Transition*> first_transition_;
};

}  // namespace

base::Diagnostics validate(const Net& net) {
  base::Diagnostics diag;
  Validator(net, diag).run();
  return diag;
}

}  // namespace cellnet::net
