// SPDX-License-Identifier: Apache-2.0
// Reading a net file and expanding its macro places into their subnets (paper Fig. 2, 3, 4c, 17).
#include "cellnet/net/load.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

#include "cellnet/base/text_file.hpp"
#include "cellnet/net/condition.hpp"
#include "cellnet/net/derived_signal.hpp"
#include "cellnet/net/gate.hpp"
#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/net/io/yaml_reader.hpp"
#include "cellnet/net/validate.hpp"

namespace cellnet::net {
namespace {

constexpr std::size_t MAX_NET_FILE_BYTES = 64U * 1024U * 1024U;
constexpr std::size_t MAX_INCLUDE_DEPTH = 32;

std::string canonical_key(const std::string& path) {
  std::error_code ec;
  auto c = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : c.string();
}

class Expander {
 public:
  explicit Expander(base::Diagnostics& diag) : diag_(diag) {}

  /// Expands every macro place of `net` in place; `stack` holds the files being expanded (for cycles).
  void expand(Net& net, std::vector<std::string>& stack) {
    std::vector<Place> kept;
    std::vector<Place> added_places;
    std::vector<Transition> added_transitions;
    for (auto& macro : net.places) {
      if (macro.subnet.empty()) {
        kept.push_back(std::move(macro));
        continue;
      }
      auto sub = load_subnet(macro, stack);
      if (!sub) continue;
      splice(net, macro, *sub, added_places, added_transitions);
    }
    net.places = std::move(kept);
    net.places.insert(net.places.end(), std::make_move_iterator(added_places.begin()),
                      std::make_move_iterator(added_places.end()));
    net.transitions.insert(net.transitions.end(), std::make_move_iterator(added_transitions.begin()),
                           std::make_move_iterator(added_transitions.end()));
  }

 private:
  std::optional<Net> load_subnet(const Place& macro, std::vector<std::string>& stack) {
    const std::string key = canonical_key(macro.subnet);
    if (std::find(stack.begin(), stack.end(), key) != stack.end()) {
      std::string chain;
      for (const auto& s : stack) chain += s + " -> ";
      diag_.error(macro.where, "circular subnet include: macro place '" + macro.id + "' names " + macro.subnet +
                                   ", which is already being expanded (" + chain + key + ")");
      return std::nullopt;
    }
    if (stack.size() >= MAX_INCLUDE_DEPTH) {
      diag_.error(macro.where, "subnets nested deeper than " + std::to_string(MAX_INCLUDE_DEPTH) + " levels");
      return std::nullopt;
    }
    if (!std::filesystem::exists(macro.subnet)) {
      diag_.error(macro.where, "subnet file '" + macro.subnet + "' of macro place '" + macro.id + "' does not exist");
      return std::nullopt;
    }
    LoadResult sub = read_net_file(macro.subnet);
    if (sub.net) sub.diagnostics.append(validate(*sub.net));
    if (!sub.ok()) {
      diag_.append(sub.diagnostics);
      diag_.error(macro.where, "subnet of macro place '" + macro.id + "' (" + macro.subnet + ") has errors");
      return std::nullopt;
    }
    if (!sub.net->interface) {
      diag_.error(macro.where, "subnet " + macro.subnet + " of macro place '" + macro.id +
                                   "' has no `interface:` naming its entry and exit places");
      return std::nullopt;
    }
    stack.push_back(key);
    expand(*sub.net, stack);
    stack.pop_back();
    return sub.net;
  }

  static std::string qualify_gate(const std::string& prefix, const GateRef& g) {
    auto parsed = parse_gate(g.text);
    if (!parsed || parsed->kind == GateKind::SIGNAL) return g.text;
    return std::string(gate_prefix(parsed->kind)) + prefix + parsed->name;
  }

  void splice(Net& parent, const Place& macro, Net& sub, std::vector<Place>& places,
              std::vector<Transition>& transitions) {
    const std::string prefix = macro.id + "/";
    parent.macros.push_back({macro.id, macro.subnet});
    for (auto& e : sub.layout) parent.layout.push_back({prefix + e.id, e.at, e.where});
    for (const auto& inner : sub.macros) parent.macros.push_back({prefix + inner.id, inner.subnet});
    std::map<std::string, std::string> renamed;
    for (auto& p : sub.places) {
      renamed[p.id] = prefix + p.id;
      p.id = prefix + p.id;
      if (p.controller.empty()) p.controller = macro.controller;
    }
    for (const auto& id : sub.interface->entry) {
      for (auto& p : sub.places) {
        if (p.id == prefix + id) p.tokens += macro.tokens;
      }
    }
    auto rename_arcs = [&](std::vector<Arc>& arcs) {
      for (auto& a : arcs) a.place = renamed.count(a.place) ? renamed[a.place] : a.place;
    };
    for (auto& t : sub.transitions) {
      t.id = prefix + t.id;
      if (t.controller.empty()) t.controller = macro.controller;
      rename_arcs(t.inputs);
      rename_arcs(t.outputs);
      rename_arcs(t.reads);
      for (auto& g : t.permissive) g.text = qualify_gate(prefix, g);
      for (auto& g : t.inhibitive) g.text = qualify_gate(prefix, g);
    }
    // The parent's arcs into the macro place now lead to the entry places, arcs out of it leave the exits.
    auto rewire = [&](std::vector<Arc>& arcs, const std::vector<std::string>& ends) {
      std::vector<Arc> out;
      for (auto& a : arcs) {
        if (a.place != macro.id) {
          out.push_back(a);
          continue;
        }
        for (const auto& e : ends) out.push_back(Arc{prefix + e, a.weight, a.where});
      }
      arcs = std::move(out);
    };
    for (auto& t : parent.transitions) {
      rewire(t.outputs, sub.interface->entry);
      rewire(t.inputs, sub.interface->exit);
    }
    for (auto& p : sub.places) places.push_back(std::move(p));
    for (auto& t : sub.transitions) transitions.push_back(std::move(t));
    // Signals are global, so a subnet's derived signals join its parent's; one name means one expression.
    for (auto& d : sub.derived) {
      const auto same = std::find_if(parent.derived.begin(), parent.derived.end(),
                                     [&](const DerivedSignalDecl& o) { return o.name == d.name; });
      if (same == parent.derived.end()) {
        parent.derived.push_back(std::move(d));
      } else if (same->expression != d.expression) {
        diag_.error(d.where, "derived signal '" + d.name + "' of subnet " + sub.file + " differs from the one at " +
                                 same->where.file + ":" + std::to_string(same->where.line));
      }
    }
    // A subnet's shared variables are qualified like its places, so two expansions never share one.
    for (auto& v : sub.variables) {
      v.name = prefix + v.name;
      if (!v.mutex.empty()) v.mutex = prefix + v.mutex;
      parent.variables.push_back(std::move(v));
    }
  }

  base::Diagnostics& diag_;
};

}  // namespace

LoadResult read_net_file(const std::string& path) {
  LoadResult result;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    result.diagnostics.error(base::SourceLocation{path, 0, 0}, "is a directory, not a net file");
    return result;
  }
  std::optional<std::string> read = base::read_text_file(path);
  if (!read) {
    result.diagnostics.error(base::SourceLocation{path, 0, 0}, "cannot open the net file");
    return result;
  }
  std::string text = std::move(*read);
  if (text.size() > MAX_NET_FILE_BYTES) {
    result.diagnostics.error(base::SourceLocation{path, 0, 0}, "net file is larger than 64 MiB");
    return result;
  }
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".pnml" || ext == ".PNML") return parse_pnml(text, path);
  return parse_net_yaml(text, path);
}

namespace {

/// Puts the `layout:` section's positions on the expanded net's places and transitions.
void apply_layout(Net& net, base::Diagnostics& diag) {
  std::map<std::string, std::optional<Position>*> by_id;
  for (auto& p : net.places) by_id[p.id] = &p.position;
  for (auto& t : net.transitions) by_id[t.id] = &t.position;
  for (const auto& e : net.layout) {
    const auto it = by_id.find(e.id);
    if (it == by_id.end()) {
      diag.error(e.where, "`layout` names '" + e.id + "', which is no place or transition of the net");
      continue;
    }
    *it->second = e.at;
  }
}

/// Validates and expands what read_net_file or a given text produced.
LoadResult expand_read_net(LoadResult result, const std::string& path) {
  if (!result.net) return result;
  result.diagnostics.append(validate(*result.net));
  if (!result.diagnostics.ok()) return result;
  std::vector<std::string> stack{canonical_key(path)};
  Expander(result.diagnostics).expand(*result.net, stack);
  if (!result.diagnostics.ok()) return result;
  // The expanded whole must hold together too (a subnet may clash with a parent id).
  result.diagnostics.append(validate(*result.net));
  if (result.diagnostics.ok()) apply_layout(*result.net, result.diagnostics);
  if (result.diagnostics.ok() && !result.net->derived.empty()) validate_derived(*result.net, result.diagnostics);
  // Properties name places and transitions as expanded (`to_station/subgoal`), so they are bound only now.
  if (result.diagnostics.ok() && !result.net->properties.empty()) {
    bind_properties(*result.net, *compile(*result.net), result.diagnostics);
  }
  return result;
}

}  // namespace

LoadResult load_net(const std::string& path) { return expand_read_net(read_net_file(path), path); }

LoadResult load_net_text(std::string_view text, const std::string& path) {
  if (text.size() > MAX_NET_FILE_BYTES) {
    LoadResult result;
    result.diagnostics.error(base::SourceLocation{path, 0, 0}, "net text is larger than 64 MiB");
    return result;
  }
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool pnml = ext == ".pnml" || ext == ".PNML";
  return expand_read_net(pnml ? parse_pnml(text, path) : parse_net_yaml(text, path), path);
}

}  // namespace cellnet::net
