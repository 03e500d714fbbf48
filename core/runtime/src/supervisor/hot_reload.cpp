// SPDX-License-Identifier: Apache-2.0
// What a hot reload checks before it swaps the net of a running cell.
#include "cellnet/runtime/hot_reload.hpp"

#include <cstdio>

#include "cellnet/analysis/analysis.hpp"
#include "cellnet/net/io/dot_writer.hpp"
#include "cellnet/net/io/yaml_writer.hpp"

namespace cellnet::runtime {
namespace {

std::string marking_text(const std::map<std::string, std::uint32_t>& marking) {
  std::string out;
  for (const auto& [place, tokens] : marking) {
    out += (out.empty() ? "" : " ") + place + (tokens > 1 ? "*" + std::to_string(tokens) : "");
  }
  return out.empty() ? "(empty)" : out;
}

std::string sequence_text(const std::vector<std::string>& transitions) {
  std::string out;
  for (const auto& t : transitions) out += (out.empty() ? "" : " ") + t;
  return out.empty() ? "the initial marking" : "after " + out;
}

}  // namespace

std::vector<std::string> reload_refusals(const engine::Engine& running, const net::CompiledNet& next) {
  const net::CompiledNet& now = running.net();
  std::vector<std::string> out;
  for (net::PlaceId p = 0; p < now.place_count(); ++p) {
    const std::uint32_t tokens = running.marking()[p];
    const std::string& id = now.place_ids[p];
    const auto q = next.find_place(id);
    if (tokens > 0 && q < 0) {
      out.push_back("place '" + id + "' holds " + std::to_string(tokens) +
                    " token(s) and the new net has no place '" + id + "', so they would be lost");
      continue;
    }
    if (q < 0) continue;
    const auto n = static_cast<net::PlaceId>(q);
    if (next.capacity[n] != net::UNBOUNDED && tokens > next.capacity[n]) {
      out.push_back("place '" + id + "' holds " + std::to_string(tokens) + " token(s), more than its capacity " +
                    std::to_string(next.capacity[n]) + " in the new net");
    }
    if (running.running_command(p) == 0) continue;
    const auto& action = now.actions[static_cast<std::size_t>(now.place_action[p])];
    const std::string what = "place '" + id + "' runs command " + action.command + " on device '" + action.device + "'";
    if (next.place_action[n] < 0) {
      out.push_back(what + " and is no action place in the new net, so nothing would take its end status");
    } else if (const auto& other = next.actions[static_cast<std::size_t>(next.place_action[n])];
               other.device != action.device) {
      out.push_back(what + " and the new net binds it to device '" + other.device + "'");
    }
  }
  for (net::SignalId s = 0; s < now.signals.size(); ++s) {
    if (running.forced(s) && next.find_signal(now.signals[s].name) < 0) {
      out.push_back("signal '" + now.signals[s].name + "' is forced and the new net has no signal '" +
                    now.signals[s].name + "' (release it first)");
    }
  }
  return out;
}

ReloadAnalysis analyse_for_reload(const net::CompiledNet& next, std::uint64_t max_states,
                                  std::vector<net::Property> properties) {
  analysis::AnalysisOptions options;
  options.max_states = max_states;
  options.invariants = false;
  // Only what can refuse the swap; the search stops once each is decided.
  options.questions = analysis::question::DEADLOCK | analysis::question::CONTACT | analysis::question::PROPERTIES;
  options.properties = std::move(properties);
  const analysis::AnalysisReport report = analyze(next, options);
  ReloadAnalysis out;
  out.states = report.states;
  out.partial = report.partial;
  if (report.deadlock.value_or(false) || !report.deadlocks.empty()) {
    std::string text = "the new net can reach a deadlock";
    if (!report.deadlocks.empty()) {
      const analysis::Deadlock& d = report.deadlocks.front();
      text += ": marking " + marking_text(d.marking) + ", " + sequence_text(d.witness);
    }
    out.refusals.push_back(text);
  }
  if (!report.contact.empty()) {
    const analysis::Contact& c = report.contact.front();
    std::string full;
    for (const auto& p : c.full_places) full += (full.empty() ? "'" : ", '") + p + "'";
    out.refusals.push_back("the new net can reach a contact situation: transition '" + c.transition +
                           "' has its inputs marked but output place " + full + " full, at marking " +
                           marking_text(c.marking) + ", " + sequence_text(c.witness));
  } else if (report.contact_count > 0) {
    out.refusals.push_back("the new net can reach a contact situation (" + std::to_string(report.contact_count) +
                           " markings)");
  }
  for (const auto& p : report.properties) {
    if (p.holds.value_or(true)) continue;
    std::string text = std::string("the new net breaks its property '") + p.name + "' (" + net::to_string(p.kind) + ")";
    if (p.witness) text += ": marking " + marking_text(p.witness->marking) + ", " + sequence_text(p.witness->witness);
    out.refusals.push_back(text);
  }
  return out;
}

}  // namespace cellnet::runtime
