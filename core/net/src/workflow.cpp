// SPDX-License-Identifier: Apache-2.0
// Work-flow graphs (paper Fig. 13): reading their files with FILE:LINE:COL, and the conceptual net they become.
#include "cellnet/net/workflow.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "cellnet/base/suggest.hpp"
#include "cellnet/base/text_file.hpp"
#include "cellnet/base/yaml_marks.hpp"
#include "cellnet/net/validate.hpp"

namespace cellnet::net {
namespace {

class WorkflowReader {
 public:
  WorkflowReader(std::string file, base::Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}

  std::optional<Workflow> read(const YAML::Node& root) {
    if (!root.IsMap()) {
      diag_.error(loc(root), "a work-flow file is a mapping with `machines:`, `steps:` and `flows:`");
      return std::nullopt;
    }
    base::check_keys(file_, root, "work-flow file", {"workflow", "machines", "resources", "steps", "flows"}, diag_);
    Workflow w;
    w.file = file_;
    w.where = loc(root);
    w.name = "workflow";
    if (const auto n = root["workflow"]) w.name = text(n, "`workflow` (its name)");
    each(root, "machines", "{id: M, device: D}", [&](const YAML::Node& n) {
      base::check_keys(file_, n, "machine", {"id", "device", "label"}, diag_);
      WorkflowMachine m{required(n, "id", "machine"), optional(n, "device"), optional(n, "label"), loc(n)};
      if (m.device.empty()) m.device = m.id;
      w.machines.push_back(std::move(m));
    });
    each(root, "resources", "{id: R}", [&](const YAML::Node& n) {
      base::check_keys(file_, n, "resource", {"id", "label"}, diag_);
      w.resources.push_back(WorkflowResource{required(n, "id", "resource"), optional(n, "label"), loc(n)});
    });
    each(root, "steps", "{id: S, machine: M}", [&](const YAML::Node& n) {
      base::check_keys(file_, n, "step", {"id", "label", "machine", "with", "device", "command", "resources"}, diag_);
      WorkflowStep s;
      s.where = loc(n);
      s.id = required(n, "id", "step");
      s.label = optional(n, "label");
      s.machine = required(n, "machine", "step '" + s.id + "'");
      s.with = names(n["with"], "`with`");
      s.device = optional(n, "device");
      s.command = optional(n, "command");
      s.resources = names(n["resources"], "`resources`");
      w.steps.push_back(std::move(s));
    });
    each(root, "flows", "{from: S, to: T}", [&](const YAML::Node& n) {
      base::check_keys(file_, n, "flow", {"id", "label", "from", "to", "permissive", "inhibitive"}, diag_);
      WorkflowFlow f;
      f.where = loc(n);
      f.id = optional(n, "id");
      f.label = optional(n, "label");
      f.from = optional(n, "from");
      f.to = optional(n, "to");
      f.permissive = names(n["permissive"], "`permissive`");
      f.inhibitive = names(n["inhibitive"], "`inhibitive`");
      w.flows.push_back(std::move(f));
    });
    if (w.machines.empty()) diag_.error(loc(root), "a work flow needs at least one machine (`machines:`)");
    if (w.steps.empty()) diag_.error(loc(root), "a work flow needs at least one step (`steps:`)");
    return w;
  }

 private:
  base::SourceLocation loc(const YAML::Node& n) const { return base::yaml_location(file_, n); }

  /// Calls `one` for every mapping of the optional list `root[key]`.
  template <class One>
  void each(const YAML::Node& root, const char* key, const char* shape, const One& one) {
    const YAML::Node list = root[key];
    if (!list) return;
    if (!list.IsSequence()) {
      diag_.error(loc(list), std::string("`") + key + "` must be a list of " + shape);
      return;
    }
    for (const auto& item : list) {
      if (item.IsMap()) {
        one(item);
      } else {
        diag_.error(loc(item), std::string("an entry of `") + key + "` is a mapping " + shape);
      }
    }
  }

  std::string text(const YAML::Node& n, const std::string& what) {
    if (n.IsScalar() && !n.Scalar().empty()) return n.Scalar();
    diag_.error(loc(n), what + " must be a single, non-empty value");
    return {};
  }
  std::string optional(const YAML::Node& map, const char* key) {
    const YAML::Node n = map[key];
    return n ? text(n, std::string("`") + key + "`") : std::string{};
  }
  std::string required(const YAML::Node& map, const char* key, const std::string& what) {
    if (map[key]) return optional(map, key);
    diag_.error(loc(map), what + " has no `" + key + "`");
    return {};
  }
  /// A name or a list of names.
  std::vector<std::string> names(const YAML::Node& n, const std::string& what) {
    std::vector<std::string> out;
    if (!n) return out;
    if (n.IsScalar()) {
      out.push_back(text(n, what));
      return out;
    }
    if (!n.IsSequence()) {
      diag_.error(loc(n), what + " must be a name or a list of names");
      return out;
    }
    for (const auto& item : n) out.push_back(text(item, what + " entry"));
    return out;
  }

  std::string file_;
  base::Diagnostics& diag_;
};

/// Checks what a work flow's entries name: unique ids, known machines, steps and resources.
class WorkflowChecker {
 public:
  WorkflowChecker(const Workflow& w, base::Diagnostics& diag) : w_(w), diag_(diag) {}

  void run() {
    for (const auto& m : w_.machines) unique(machines_, m.id, m.where, "machine");
    for (const auto& r : w_.resources) unique(resources_, r.id, r.where, "resource");
    for (const auto& s : w_.steps) unique(steps_, s.id, s.where, "step");
    for (const auto& s : w_.steps) {
      known(machines_, s.machine, s.where, "step '" + s.id + "': no machine");
      for (const auto& m : s.with) {
        known(machines_, m, s.where, "step '" + s.id + "': `with` names no machine");
        if (m == s.machine) diag_.error(s.where, "step '" + s.id + "': machine '" + m + "' is in charge, not `with` it");
      }
      for (const auto& r : s.resources) known(resources_, r, s.where, "step '" + s.id + "': no resource");
    }
    for (const auto& f : w_.flows) {
      if (f.from.empty() && f.to.empty()) diag_.error(f.where, "a flow needs `from:`, `to:` or both");
      if (!f.from.empty()) known(steps_, f.from, f.where, "flow: `from` names no step");
      if (!f.to.empty()) known(steps_, f.to, f.where, "flow: `to` names no step");
      if (!f.from.empty() && f.from == f.to) diag_.error(f.where, "a flow from step '" + f.from + "' to itself");
    }
  }

 private:
  void unique(std::vector<std::string>& ids, const std::string& id, const base::SourceLocation& where,
              const char* what) {
    if (id.empty()) return;
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) {
      diag_.error(where, std::string("duplicate ") + what + " '" + id + "'");
      return;
    }
    ids.push_back(id);
  }
  void known(const std::vector<std::string>& ids, const std::string& id, const base::SourceLocation& where,
             const std::string& what) {
    if (id.empty() || std::find(ids.begin(), ids.end(), id) != ids.end()) return;
    diag_.error(where, what + " '" + id + "'" + base::did_you_mean(id, ids));
  }

  const Workflow& w_;
  base::Diagnostics& diag_;
  std::vector<std::string> machines_;
  std::vector<std::string> resources_;
  std::vector<std::string> steps_;
};

/// Builds the conceptual net: the places first, then one transition per flow, entry and exit.
class ConceptualNet {
 public:
  explicit ConceptualNet(const Workflow& w) : w_(w) {}

  Net build() {
    net_.name = w_.name;
    net_.file = w_.file;
    net_.where = w_.where;
    for (const auto& m : w_.machines) {
      net_.places.push_back(plain(idle(m.id), 1, m.label.empty() ? m.id + " idle" : m.label + " idle", m.id, m.where));
    }
    for (const auto& r : w_.resources) {
      Place p = plain(r.id, 1, r.label.empty() ? "shared resource " + r.id : r.label, "", r.where);
      p.mutex = true;
      net_.places.push_back(std::move(p));
    }
    for (const auto& s : w_.steps) add_step(s);
    for (const auto& f : w_.flows) add_flow(f.id, f.label, step(f.from), step(f.to), f.permissive, f.inhibitive, f.where);
    for (const auto& s : w_.steps) {
      auto enters = [&](const WorkflowFlow& f) { return f.to == s.id; };
      auto leaves = [&](const WorkflowFlow& f) { return f.from == s.id; };
      if (std::none_of(w_.flows.begin(), w_.flows.end(), enters)) add_flow("", "", nullptr, &s, {}, {}, s.where);
      if (std::none_of(w_.flows.begin(), w_.flows.end(), leaves)) add_flow("", "", &s, nullptr, {}, {}, s.where);
    }
    return std::move(net_);
  }

 private:
  static std::string idle(const std::string& machine) { return machine + "_idle"; }
  static std::string attends(const std::string& machine, const std::string& step) { return machine + "_in_" + step; }

  static Place plain(std::string id, std::uint32_t tokens, std::string label, std::string controller,
                     const base::SourceLocation& where) {
    Place p;
    p.id = std::move(id);
    p.tokens = tokens;
    p.label = std::move(label);
    p.controller = std::move(controller);
    p.where = where;
    return p;
  }

  const WorkflowStep* step(const std::string& id) const {
    for (const auto& s : w_.steps) {
      if (s.id == id) return &s;
    }
    return nullptr;
  }
  const WorkflowMachine& machine(const std::string& id) const {
    return *std::find_if(w_.machines.begin(), w_.machines.end(), [&](const WorkflowMachine& m) { return m.id == id; });
  }
  static std::vector<std::string> machines_of(const WorkflowStep* s) {
    std::vector<std::string> out;
    if (s == nullptr) return out;
    out.push_back(s->machine);
    out.insert(out.end(), s->with.begin(), s->with.end());
    return out;
  }
  static std::vector<std::string> resources_of(const WorkflowStep* s) {
    return s == nullptr ? std::vector<std::string>{} : s->resources;
  }
  /// The step's own places: its action place and one per attending machine.
  static std::vector<std::string> places_of(const WorkflowStep* s) {
    std::vector<std::string> out;
    if (s == nullptr) return out;
    out.push_back(s->id);
    for (const auto& m : s->with) out.push_back(attends(m, s->id));
    return out;
  }

  void add_step(const WorkflowStep& s) {
    std::string command = s.command;
    if (command.empty()) {
      command = s.id;
      std::transform(command.begin(), command.end(), command.begin(),
                     [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    }
    Place p = plain(s.id, 0, s.label.empty() ? s.id : s.label, s.machine, s.where);
    ActionBinding action;
    action.device = s.device.empty() ? machine(s.machine).device : s.device;
    action.command = command;
    action.where = s.where;
    p.action = action;
    net_.places.push_back(std::move(p));
    for (const auto& m : s.with) {
      net_.places.push_back(plain(attends(m, s.id), 0, m + " attends " + s.id, m, s.where));
    }
  }

  /// The part goes from `from` to `to` (either may be null: it enters or leaves the work flow). The transition
  /// takes the machines and resources `to` needs that `from` did not hold, and gives back those `from` held
  /// that `to` does not need.
  void add_flow(const std::string& id, const std::string& label, const WorkflowStep* from, const WorkflowStep* to,
                const std::vector<std::string>& permissive, const std::vector<std::string>& inhibitive,
                const base::SourceLocation& where) {
    Transition t;
    t.where = where;
    t.id = !id.empty() ? id : from == nullptr ? "start_" + to->id : to == nullptr ? "end_" + from->id
                                                                              : from->id + "_to_" + to->id;
    t.label = label;
    t.controller = to != nullptr ? to->machine : from->machine;
    auto arc = [&](const std::string& place) { return Arc{place, 1, where}; };
    for (const auto& p : places_of(from)) t.inputs.push_back(arc(p));
    for (const auto& p : places_of(to)) t.outputs.push_back(arc(p));
    hand_over(machines_of(from), machines_of(to), t, [](const std::string& m) { return idle(m); });
    hand_over(resources_of(from), resources_of(to), t, [](const std::string& r) { return r; });
    for (const auto& g : permissive) t.permissive.push_back(GateRef{g, where});
    for (const auto& g : inhibitive) t.inhibitive.push_back(GateRef{g, where});
    net_.transitions.push_back(std::move(t));
  }

  /// Held only before: given back (an output); needed only after: taken (an input).
  template <class PlaceOf>
  static void hand_over(const std::vector<std::string>& before, const std::vector<std::string>& after, Transition& t,
                        const PlaceOf& place_of) {
    auto has = [](const std::vector<std::string>& list, const std::string& x) {
      return std::find(list.begin(), list.end(), x) != list.end();
    };
    for (const auto& x : after) {
      if (!has(before, x)) t.inputs.push_back(Arc{place_of(x), 1, t.where});
    }
    for (const auto& x : before) {
      if (!has(after, x)) t.outputs.push_back(Arc{place_of(x), 1, t.where});
    }
  }

  const Workflow& w_;
  Net net_;
};

}  // namespace

WorkflowResult parse_workflow(std::string_view text, const std::string& file) {
  WorkflowResult result;
  try {
    const YAML::Node root = YAML::Load(std::string{text});
    if (!root || root.IsNull()) {
      result.diagnostics.error(base::SourceLocation{file, 1, 1}, "the file is empty; a work flow needs `machines:`, "
                                                                 "`steps:` and `flows:`");
      return result;
    }
    result.workflow = WorkflowReader(file, result.diagnostics).read(root);
  } catch (const YAML::Exception& e) {
    result.diagnostics.error(base::exception_location(file, e), "YAML: " + e.msg);
    result.workflow.reset();
  }
  if (result.workflow) WorkflowChecker(*result.workflow, result.diagnostics).run();
  return result;
}

WorkflowResult read_workflow_file(const std::string& path) {
  return base::parse_text_file<WorkflowResult>(path, "work-flow file", parse_workflow);
}

Net conceptual_net(const Workflow& workflow) { return ConceptualNet(workflow).build(); }

LoadResult workflow_net(const std::string& path) {
  LoadResult result;
  auto read = read_workflow_file(path);
  result.diagnostics = std::move(read.diagnostics);
  if (!read.workflow || !result.diagnostics.ok()) return result;
  result.net = conceptual_net(*read.workflow);
  result.diagnostics.append(validate(*result.net));
  return result;
}

}  // namespace cellnet::net
