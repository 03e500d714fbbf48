// SPDX-License-Identifier: Apache-2.0
// Writes a Net in the YAML net format, in the same shape a person writes it (flow style for short lists).
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/net/io/yaml_writer.hpp"

namespace cellnet::net {
namespace {

std::string relative_to(const std::string& path, const std::string& output_file) {
  if (path.empty()) return path;
  std::filesystem::path p(path);
  std::filesystem::path base = std::filesystem::path(output_file).parent_path();
  if (p.is_absolute() || base.empty()) return p.lexically_normal().string();
  std::error_code ec;
  auto abs_p = std::filesystem::absolute(p, ec);
  auto abs_base = std::filesystem::absolute(base, ec);
  auto rel = abs_p.lexically_normal().lexically_relative(abs_base.lexically_normal());
  return rel.empty() ? p.string() : rel.string();
}

void emit_arcs(YAML::Emitter& out, const char* key, const std::vector<Arc>& arcs) {
  if (arcs.empty()) return;
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& a : arcs) {
    if (a.weight == 1) {
      out << a.place;
    } else {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "place" << YAML::Value << a.place << YAML::Key << "weight"
          << YAML::Value << a.weight << YAML::EndMap;
    }
  }
  out << YAML::EndSeq;
}

void emit_gates(YAML::Emitter& out, const char* key, const std::vector<GateRef>& gates) {
  if (gates.empty()) return;
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& g : gates) out << g.text;
  out << YAML::EndSeq;
}

void emit_position(YAML::Emitter& out, const std::optional<Position>& pos) {
  if (!pos) return;
  out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << pos->x << pos->y << YAML::EndSeq;
}

void emit_string(YAML::Emitter& out, const char* key, const std::string& value) {
  if (!value.empty()) out << YAML::Key << key << YAML::Value << value;
}

}  // namespace

std::string to_yaml(const Net& net, const std::string& output_file) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "net" << YAML::Value << net.name;
  out << YAML::Key << "semantics" << YAML::Value << to_string(net.semantics);
  if (net.policy != Policy::FIRST || net.seed != 0) {
    out << YAML::Key << "arbitration" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "policy"
        << YAML::Value << to_string(net.policy);
    if (net.seed != 0) out << YAML::Key << "seed" << YAML::Value << net.seed;
    out << YAML::EndMap;
  }
  if (net.interface) {
    out << YAML::Key << "interface" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "entry" << YAML::Value << YAML::Flow << net.interface->entry;
    out << YAML::Key << "exit" << YAML::Value << YAML::Flow << net.interface->exit;
    out << YAML::EndMap;
  }
  emit_string(out, "cycle", net.cycle);
  out << YAML::Key << "places" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : net.places) {
    const bool simple = !p.action && p.subnet.empty() && !p.position && p.label.empty() && p.controller.empty() &&
                        !p.mutex && p.tokens == 0 && p.capacity == 1;
    if (simple) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << p.id << YAML::EndMap;
      continue;
    }
    out << (p.action ? YAML::Block : YAML::Flow) << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << p.id;
    emit_string(out, "label", p.label);
    if (p.tokens != 0) out << YAML::Key << "tokens" << YAML::Value << p.tokens;
    if (p.capacity == UNBOUNDED) {
      out << YAML::Key << "capacity" << YAML::Value << "unbounded";
    } else if (p.capacity != 1) {
      out << YAML::Key << "capacity" << YAML::Value << p.capacity;
    }
    emit_string(out, "controller", p.controller);
    if (p.mutex) out << YAML::Key << "mutex" << YAML::Value << true;
    emit_string(out, "subnet", relative_to(p.subnet, output_file));
    emit_position(out, p.position);
    if (p.action) {
      const auto& a = *p.action;
      out << YAML::Key << "action" << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "device" << YAML::Value << a.device;
      out << YAML::Key << "command" << YAML::Value << a.command;
      emit_string(out, "program", relative_to(a.program, output_file));
      emit_string(out, "positions", relative_to(a.positions, output_file));
      if (!a.params.empty()) {
        out << YAML::Key << "params" << YAML::Value << YAML::Flow << YAML::BeginMap;
        for (const auto& [k, v] : a.params) out << YAML::Key << k << YAML::Value << v;
        out << YAML::EndMap;
      }
      if (a.timeout_s) out << YAML::Key << "timeout" << YAML::Value << *a.timeout_s;
      if (!a.alarm.empty() && a.alarm != "timeout:" + p.id) out << YAML::Key << "alarm" << YAML::Value << a.alarm;
      out << YAML::EndMap;
      if (a.on_alarm != OnAlarm::DEFAULT) {
        out << YAML::Key << "on_alarm" << YAML::Value << (a.on_alarm == OnAlarm::NET ? "net" : "stop_cell");
      }
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "transitions" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : net.transitions) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << t.id;
    emit_string(out, "label", t.label);
    emit_arcs(out, "in", t.inputs);
    emit_arcs(out, "out", t.outputs);
    emit_arcs(out, "read", t.reads);
    emit_gates(out, "permissive", t.permissive);
    emit_gates(out, "inhibitive", t.inhibitive);
    if (t.priority != 0) out << YAML::Key << "priority" << YAML::Value << t.priority;
    emit_string(out, "controller", t.controller);
    emit_position(out, t.position);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (!net.variables.empty()) {
    out << YAML::Key << "variables" << YAML::Value << YAML::BeginSeq;
    for (const auto& v : net.variables) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << v.name << YAML::Key << "doubles"
          << YAML::Value << v.doubles;
      emit_string(out, "mutex", v.mutex);
      emit_string(out, "writer", v.writer);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!net.properties.empty()) {
    out << YAML::Key << "properties" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : net.properties) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.name << YAML::Key
          << to_string(p.kind) << YAML::Value << YAML::DoubleQuoted << p.condition << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!net.derived.empty()) {
    out << YAML::Key << "derived" << YAML::Value << YAML::BeginMap;
    for (const auto& d : net.derived) out << YAML::Key << d.name << YAML::Value << YAML::DoubleQuoted << d.expression;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace cellnet::net
