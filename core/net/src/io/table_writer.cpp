// SPDX-License-Identifier: Apache-2.0
// The compiled net as text tables: what the controller actually loads (paper section 5, "tabular form").
#include <iomanip>
#include <sstream>

#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/net/io/table_writer.hpp"

namespace cellnet::net {
namespace {

std::string mask_bits(const BitSet& mask, std::size_t size) {
  std::string bits;
  for (std::size_t i = 0; i < size; ++i) bits += mask.test(i) ? '1' : '0';
  return bits;
}

std::string arc_list(const CompiledNet& c, const std::vector<WeightedPlace>& arcs) {
  std::string out;
  for (const auto& a : arcs) {
    if (!out.empty()) out += ' ';
    out += std::to_string(a.place);
    if (a.weight != 1) out += '*' + std::to_string(a.weight);
  }
  (void)c;
  return out.empty() ? "-" : out;
}

std::string gate_list(const CompiledNet& c, const std::vector<CompiledGate>& gates, const std::vector<bool>* implicit) {
  std::string out;
  for (std::size_t i = 0; i < gates.size(); ++i) {
    if (!out.empty()) out += ' ';
    const auto& g = gates[i];
    out += g.kind == GateKind::PLACE ? "place:" + c.place_ids[g.index] : "s" + std::to_string(g.index);
    if (implicit && (*implicit)[i]) out += "(implicit)";
  }
  return out.empty() ? "-" : out;
}

}  // namespace

std::string to_table(const CompiledNet& c) {
  std::ostringstream out;
  out << "net " << c.name << "  semantics " << to_string(c.semantics) << "  arbitration " << to_string(c.policy)
      << " seed " << c.seed << "\n";
  out << c.place_count() << " places, " << c.transition_count() << " transitions, " << c.signals.size()
      << " signals, " << c.actions.size() << " actions\n\n";
  out << "places\n  idx  tokens  cap        controller  id  [action]\n";
  for (PlaceId p = 0; p < c.place_count(); ++p) {
    out << "  " << std::setw(3) << p << "  " << std::setw(6) << c.initial[p] << "  " << std::setw(9)
        << (c.capacity[p] == UNBOUNDED ? std::string("inf") : std::to_string(c.capacity[p])) << "  " << std::setw(10)
        << (c.place_controller[p].empty() ? "-" : c.place_controller[p]) << "  " << c.place_ids[p];
    if (c.place_mutex[p]) out << "  mutex";
    if (c.place_action[p] >= 0) {
      const auto& a = c.actions[static_cast<std::size_t>(c.place_action[p])];
      out << "  [" << a.device << " " << a.command;
      if (!a.program.empty()) out << " program=" << a.program;
      if (!a.positions.empty()) out << " positions=" << a.positions;
      for (const auto& [k, v] : a.params) out << " " << k << "=" << v;
      if (a.timeout_s) out << " timeout=" << *a.timeout_s << "s alarm=" << a.alarm;
      out << "]";
    }
    out << "\n";
  }
  out << "\ntransitions (masks: one bit per place, place 0 first)\n";
  for (TransitionId t = 0; t < c.transition_count(); ++t) {
    out << "  " << std::setw(3) << t << "  " << c.transition_ids[t] << "  priority " << c.priority[t];
    if (!c.transition_controller[t].empty()) out << "  controller " << c.transition_controller[t];
    out << "\n       in   " << mask_bits(c.input_mask[t], c.place_count()) << "  " << arc_list(c, c.inputs[t]);
    out << "\n       out  " << mask_bits(c.output_mask[t], c.place_count()) << "  " << arc_list(c, c.outputs[t]);
    out << "\n       read " << mask_bits(c.read_mask[t], c.place_count()) << "  " << arc_list(c, c.reads[t]);
    out << "\n       permissive " << gate_list(c, c.permissive[t], &c.implicit_done[t]);
    out << "\n       inhibitive " << gate_list(c, c.inhibitive[t], nullptr) << "\n";
  }
  out << "\nsignals\n";
  for (SignalId s = 0; s < c.signals.size(); ++s) out << "  s" << s << "  " << c.signals[s].name << "\n";
  return out.str();
}

}  // namespace cellnet::net
