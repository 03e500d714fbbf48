// SPDX-License-Identifier: Apache-2.0
// Writes a Net as PNML: the P/T structure for every tool, cellnet's own data in toolspecific blocks.
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/net/io/pnml_writer.hpp"

namespace cellnet::net {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// A path as stored (relative to the current directory) made relative to the file being written.
std::string relative_to(const std::string& path, const std::string& output_file) {
  if (path.empty()) return path;
  const std::filesystem::path p(path);
  const std::filesystem::path base = std::filesystem::path(output_file).parent_path();
  if (p.is_absolute() || base.empty()) return p.lexically_normal().string();
  std::error_code ec;
  const auto rel = std::filesystem::absolute(p, ec).lexically_normal().lexically_relative(
      std::filesystem::absolute(base, ec).lexically_normal());
  return rel.empty() ? p.string() : rel.string();
}

void write_name(std::ostream& out, const std::string& indent, const std::string& text) {
  out << indent << "<name><text>" << escape(text) << "</text></name>\n";
}

void write_position(std::ostream& out, const std::string& indent, const std::optional<Position>& p) {
  if (!p) return;
  out << indent << "<graphics><position x=\"" << number(p->x) << "\" y=\"" << number(p->y) << "\"/></graphics>\n";
}

}  // namespace

std::string to_pnml(const Net& net, const std::string& output_file) {
  auto path = [&](const std::string& p) { return escape(relative_to(p, output_file)); };
  // PNML ids share one space: arcs and the page get ids no place or transition uses.
  std::set<std::string> used;
  for (const auto& p : net.places) used.insert(p.id);
  for (const auto& t : net.transitions) used.insert(t.id);
  auto fresh_id = [&](std::string base) {
    while (used.count(base) > 0) base += '_';
    used.insert(base);
    return base;
  };
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<pnml xmlns=\"http://www.pnml.org/version-2009/grammar/pnml\">\n";
  out << "  <net id=\"" << escape(net.name.empty() ? "net" : net.name)
      << "\" type=\"http://www.pnml.org/version-2009/grammar/ptnet\">\n";
  write_name(out, "    ", net.name);
  out << "    <toolspecific tool=\"cellnet\" version=\"1\">\n";
  if (net.semantics_given || net.semantics == Semantics::CE) {
    out << "      <semantics>" << to_string(net.semantics) << "</semantics>\n";
  }
  out << "      <arbitration policy=\"" << to_string(net.policy) << "\" seed=\"" << net.seed << "\"/>\n";
  if (net.interface) {
    out << "      <interface>";
    for (const auto& e : net.interface->entry) out << "<entry>" << escape(e) << "</entry>";
    for (const auto& e : net.interface->exit) out << "<exit>" << escape(e) << "</exit>";
    out << "</interface>\n";
  }
  out << "    </toolspecific>\n";
  out << "    <page id=\"" << escape(fresh_id((net.name.empty() ? "net" : net.name) + "-page")) << "\">\n";
  for (const auto& p : net.places) {
    out << "      <place id=\"" << escape(p.id) << "\">\n";
    write_name(out, "        ", p.label.empty() ? p.id : p.label);
    if (p.tokens > 0) out << "        <initialMarking><text>" << p.tokens << "</text></initialMarking>\n";
    write_position(out, "        ", p.position);
    const bool extra = p.capacity != 1 || p.action || !p.subnet.empty() || !p.controller.empty() || p.mutex;
    if (extra) {
      out << "        <toolspecific tool=\"cellnet\" version=\"1\">\n";
      if (p.capacity == UNBOUNDED) {
        out << "          <capacity>unbounded</capacity>\n";
      } else if (p.capacity != 1) {
        out << "          <capacity>" << p.capacity << "</capacity>\n";
      }
      if (!p.controller.empty()) out << "          <controller>" << escape(p.controller) << "</controller>\n";
      if (p.mutex) out << "          <mutex>true</mutex>\n";
      if (!p.subnet.empty()) out << "          <subnet>" << path(p.subnet) << "</subnet>\n";
      if (p.action) {
        const ActionBinding& a = *p.action;
        out << "          <action device=\"" << escape(a.device) << "\" command=\"" << escape(a.command) << "\"";
        if (!a.program.empty()) out << " program=\"" << path(a.program) << "\"";
        if (!a.positions.empty()) out << " positions=\"" << path(a.positions) << "\"";
        if (a.timeout_s) out << " timeout=\"" << number(*a.timeout_s) << "\"";
        if (!a.alarm.empty()) out << " alarm=\"" << escape(a.alarm) << "\"";
        if (a.on_alarm != OnAlarm::DEFAULT) {
          out << " on_alarm=\"" << (a.on_alarm == OnAlarm::NET ? "net" : "stop_cell") << "\"";
        }
        if (a.params.empty()) {
          out << "/>\n";
        } else {
          out << ">\n";
          for (const auto& [k, v] : a.params) {
            out << "            <param name=\"" << escape(k) << "\" value=\"" << escape(v) << "\"/>\n";
          }
          out << "          </action>\n";
        }
      }
      out << "        </toolspecific>\n";
    }
    out << "      </place>\n";
  }
  for (const auto& t : net.transitions) {
    out << "      <transition id=\"" << escape(t.id) << "\">\n";
    write_name(out, "        ", t.label.empty() ? t.id : t.label);
    write_position(out, "        ", t.position);
    if (!t.permissive.empty() || !t.inhibitive.empty() || t.priority != 0 || !t.controller.empty()) {
      out << "        <toolspecific tool=\"cellnet\" version=\"1\">\n";
      for (const auto& g : t.permissive) out << "          <permissive>" << escape(g.text) << "</permissive>\n";
      for (const auto& g : t.inhibitive) out << "          <inhibitive>" << escape(g.text) << "</inhibitive>\n";
      if (t.priority != 0) out << "          <priority>" << t.priority << "</priority>\n";
      if (!t.controller.empty()) out << "          <controller>" << escape(t.controller) << "</controller>\n";
      out << "        </toolspecific>\n";
    }
    out << "      </transition>\n";
  }
  std::size_t arc_no = 0;
  auto arc = [&](const std::string& src, const std::string& dst, std::uint32_t weight) {
    out << "      <arc id=\"" << escape(fresh_id("a" + std::to_string(arc_no++))) << "\" source=\"" << escape(src) << "\" target=\"" << escape(dst)
        << "\"><inscription><text>" << weight << "</text></inscription></arc>\n";
  };
  for (const auto& t : net.transitions) {
    for (const auto& a : t.inputs) arc(a.place, t.id, a.weight);
    for (const auto& a : t.outputs) arc(t.id, a.place, a.weight);
    // A read arc is a side loop in PNML: other tools see a place taken and put back.
    for (const auto& a : t.reads) {
      arc(a.place, t.id, a.weight);
      arc(t.id, a.place, a.weight);
    }
  }
  out << "    </page>\n  </net>\n</pnml>\n";
  return out.str();
}

}  // namespace cellnet::net
