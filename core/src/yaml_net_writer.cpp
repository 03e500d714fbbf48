// Writes the YAML net format read by yaml_net_reader.cpp; yaml-cpp's emitter does the quoting.
#include "cellnet/core/yaml_net_writer.hpp"

#include <yaml-cpp/yaml.h>

namespace cellnet::core {
namespace {

void write_arcs(YAML::Emitter& out, const char* key, const std::vector<Arc>& arcs) {
  if (arcs.empty()) return;
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& a : arcs) {
    if (a.weight == 1) {
      out << a.place;
    } else {
      out << YAML::BeginMap << YAML::Key << "place" << YAML::Value << a.place << YAML::Key << "weight"
          << YAML::Value << a.weight << YAML::EndMap;
    }
  }
  out << YAML::EndSeq;
}

void write_gates(YAML::Emitter& out, const char* key, const std::vector<GateRef>& gates) {
  if (gates.empty()) return;
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& g : gates) out << g.text;
  out << YAML::EndSeq;
}

void write_position(YAML::Emitter& out, const std::optional<Position>& p) {
  if (!p) return;
  out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << p->x << p->y << YAML::EndSeq;
}

}  // namespace

std::string to_yaml(const Net& net) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  if (!net.name.empty()) out << YAML::Key << "net" << YAML::Value << net.name;
  if (net.semantics_given || net.semantics != Semantics::CE) {
    out << YAML::Key << "semantics" << YAML::Value << to_string(net.semantics);
  }
  if (net.policy != Policy::FIRST || net.seed != 0) {
    out << YAML::Key << "arbitration" << YAML::Value << YAML::BeginMap << YAML::Key << "policy" << YAML::Value
        << to_string(net.policy) << YAML::Key << "seed" << YAML::Value << net.seed << YAML::EndMap;
  }
  if (net.interface) {
    out << YAML::Key << "interface" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "entry" << YAML::Value << YAML::Flow << net.interface->entry;
    out << YAML::Key << "exit" << YAML::Value << YAML::Flow << net.interface->exit;
    out << YAML::EndMap;
  }
  out << YAML::Key << "places" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : net.places) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << p.id;
    if (!p.label.empty()) out << YAML::Key << "label" << YAML::Value << p.label;
    if (p.tokens != 0) out << YAML::Key << "tokens" << YAML::Value << p.tokens;
    if (p.capacity == UNBOUNDED) {
      out << YAML::Key << "capacity" << YAML::Value << "unbounded";
    } else if (p.capacity != 1) {
      out << YAML::Key << "capacity" << YAML::Value << p.capacity;
    }
    if (p.action) {
      const ActionBinding& a = *p.action;
      out << YAML::Key << "action" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "device" << YAML::Value << a.device << YAML::Key << "command" << YAML::Value << a.command;
      if (!a.program.empty()) out << YAML::Key << "program" << YAML::Value << a.program;
      if (!a.positions.empty()) out << YAML::Key << "positions" << YAML::Value << a.positions;
      if (!a.params.empty()) {
        out << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
        for (const auto& [k, v] : a.params) out << YAML::Key << k << YAML::Value << v;
        out << YAML::EndMap;
      }
      if (a.timeout_s) out << YAML::Key << "timeout" << YAML::Value << *a.timeout_s;
      if (!a.alarm.empty()) out << YAML::Key << "alarm" << YAML::Value << a.alarm;
      out << YAML::EndMap;
    }
    if (!p.subnet.empty()) out << YAML::Key << "subnet" << YAML::Value << p.subnet;
    if (!p.controller.empty()) out << YAML::Key << "controller" << YAML::Value << p.controller;
    if (p.mutex) out << YAML::Key << "mutex" << YAML::Value << true;
    write_position(out, p.position);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "transitions" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : net.transitions) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << t.id;
    if (!t.label.empty()) out << YAML::Key << "label" << YAML::Value << t.label;
    write_arcs(out, "in", t.inputs);
    write_arcs(out, "out", t.outputs);
    write_arcs(out, "read", t.reads);
    write_gates(out, "permissive", t.permissive);
    write_gates(out, "inhibitive", t.inhibitive);
    if (t.priority != 0) out << YAML::Key << "priority" << YAML::Value << t.priority;
    if (!t.controller.empty()) out << YAML::Key << "controller" << YAML::Value << t.controller;
    write_position(out, t.position);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  std::string text = out.c_str();
  text += '\n';
  return text;
}

}  // namespace cellnet::core
