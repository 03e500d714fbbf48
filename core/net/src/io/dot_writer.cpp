// SPDX-License-Identifier: Apache-2.0
// Graphviz rendering of a compiled net, so `dot -Tsvg` draws what the engine runs.
#include <algorithm>
#include <set>
#include <sstream>

#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/base/quote.hpp"

namespace cellnet::net {
namespace {

std::string quoted(const std::string& s) { return base::double_quoted(s); }

std::string place_node(const CompiledNet& c, PlaceId p) { return quoted("p:" + c.place_ids[p]); }
std::string transition_node(const CompiledNet& c, TransitionId t) { return quoted("t:" + c.transition_ids[t]); }

constexpr const char* PATH_COLOUR = "#d94801";   // arcs the highlighted firing sequence uses
constexpr const char* PATH_FILL = "#fd8d3c";     // its transitions
constexpr const char* MARKING_FILL = "#fb6a4a";  // places of the highlighted marking

/// An arc's attributes: its weight when not 1, bold in the path's colour when the path uses it.
std::string arc_attributes(std::uint32_t weight, bool on_path) {
  std::string attributes;
  if (weight != 1) attributes = "label=" + quoted(std::to_string(weight));
  if (on_path) attributes += std::string(attributes.empty() ? "" : ", ") + "penwidth=2.5, color=\"" + PATH_COLOUR + "\"";
  return attributes.empty() ? std::string{} : " [" + attributes + "]";
}

/// "#1 #3": the steps of the path at which transition `id` fires; empty when it does not.
std::string steps_of(const std::vector<std::string>& path, const std::string& id) {
  std::string steps;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == id) steps += (steps.empty() ? "#" : " #") + std::to_string(i + 1);
  }
  return steps;
}

}  // namespace

std::string to_dot(const CompiledNet& c) { return to_dot(c, DotHighlight{}); }

std::string to_dot(const CompiledNet& c, const DotHighlight& highlight) {
  const bool marking_shown = !highlight.marking.empty() || !highlight.path.empty();
  std::ostringstream out;
  out << "digraph " << quoted(c.name) << " {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  if (!highlight.caption.empty()) out << "  labelloc=b;\n  label=" << quoted(highlight.caption) << ";\n";
  for (PlaceId p = 0; p < c.place_count(); ++p) {
    std::string label = c.place_labels[p].empty() ? c.place_ids[p] : c.place_ids[p] + "\n" + c.place_labels[p];
    if (c.place_action[p] >= 0) {
      const auto& a = c.actions[static_cast<std::size_t>(c.place_action[p])];
      label += "\n[" + a.device + "." + a.command + "]";
    }
    if (c.capacity[p] != 1 && c.capacity[p] != UNBOUNDED) label += "\ncap " + std::to_string(c.capacity[p]);
    const auto reached = highlight.marking.find(c.place_ids[p]);
    if (reached != highlight.marking.end() && reached->second > 1) label += "\n" + std::to_string(reached->second) + " tokens";
    out << "  " << place_node(c, p) << " [shape=circle, label=" << quoted(label);
    if (reached != highlight.marking.end()) out << ", style=filled, fillcolor=\"" << MARKING_FILL << "\", penwidth=2";
    if (c.initial[p] > 0) {
      // With a marking shown the fill is that marking's; the initial one stays written beside the place.
      if (!marking_shown) out << ", style=filled, fillcolor=\"#9ecae1\"";
      out << ", xlabel=" << quoted(std::string(c.initial[p], '*').substr(0, 8) +
                                   (c.initial[p] > 1 ? " " + std::to_string(c.initial[p]) : ""));
    }
    if (c.place_mutex[p]) out << ", peripheries=2";
    out << "];\n";
  }
  for (TransitionId t = 0; t < c.transition_count(); ++t) {
    std::string label = c.transition_labels[t].empty() ? c.transition_ids[t]
                                                       : c.transition_ids[t] + "\n" + c.transition_labels[t];
    if (c.priority[t] != 0) label += "\nprio " + std::to_string(c.priority[t]);
    const std::string steps = steps_of(highlight.path, c.transition_ids[t]);
    if (!steps.empty()) label += "\n" + steps;
    out << "  " << transition_node(c, t) << " [shape=box, height=0.2, style=filled, fillcolor=\""
        << (steps.empty() ? "#333333" : PATH_FILL) << "\", fontcolor=" << (steps.empty() ? "white" : "black")
        << ", label=" << quoted(label) << "];\n";
  }
  std::set<SignalId> drawn_signals;
  for (TransitionId t = 0; t < c.transition_count(); ++t) {
    const bool on_path =
        std::find(highlight.path.begin(), highlight.path.end(), c.transition_ids[t]) != highlight.path.end();
    for (const auto& a : c.inputs[t]) {
      out << "  " << place_node(c, a.place) << " -> " << transition_node(c, t) << arc_attributes(a.weight, on_path)
          << ";\n";
    }
    for (const auto& a : c.outputs[t]) {
      out << "  " << transition_node(c, t) << " -> " << place_node(c, a.place) << arc_attributes(a.weight, on_path)
          << ";\n";
    }
    for (const auto& a : c.reads[t]) {
      out << "  " << place_node(c, a.place) << " -> " << transition_node(c, t) << " [dir=both, color=\"#555555\"];\n";
    }
    auto gate_arc = [&](const CompiledGate& g, bool inhibitive, bool implicit) {
      std::string from;
      if (g.kind == GateKind::PLACE) {
        from = place_node(c, g.index);
      } else {
        from = quoted("s:" + c.signals[g.index].name);
        if (drawn_signals.insert(g.index).second) {
          out << "  " << from << " [shape=plaintext, fontcolor=\"#08519c\", label=" << quoted(c.signals[g.index].name)
              << "];\n";
        }
      }
      out << "  " << from << " -> " << transition_node(c, t) << " [style=dashed, color=\"#08519c\""
          << (inhibitive ? ", arrowhead=odot" : "") << (implicit ? ", constraint=false" : "") << "];\n";
    };
    for (std::size_t i = 0; i < c.permissive[t].size(); ++i) gate_arc(c.permissive[t][i], false, c.implicit_done[t][i]);
    for (const auto& g : c.inhibitive[t]) gate_arc(g, true, false);
  }
  out << "}\n";
  return out.str();
}

}  // namespace cellnet::net
