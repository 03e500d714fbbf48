// SPDX-License-Identifier: Apache-2.0
// Whether a split cell's controllers without a journal can start fresh beside the resumed ones.
#include "split/fresh_parts.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "cellnet/base/compiler_style.hpp"
#include "cellnet/net/gate.hpp"
#include "cellnet/runtime/journal_reader.hpp"

namespace cellnet::runtime::detail {
namespace {

using nlohmann::json;

/// The first record of `records` after the `start` one that changed the mirror of `gate` (a place's tokens, a
/// status signal's value), or -1.
std::int64_t first_change(const std::vector<json>& records, const net::ParsedGate& gate, const std::string& name) {
  const char* key = gate.kind == net::GateKind::PLACE ? "tokens" : "signals";
  const std::string& entry = gate.kind == net::GateKind::PLACE ? gate.name : name;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const json& r = records[i];
    if (r.value("kind", "") == "start") continue;
    if (r.contains(key) && r[key].is_object() && r[key].contains(entry)) return static_cast<std::int64_t>(i);
  }
  return -1;
}

}  // namespace

std::vector<std::string> fresh_part_conflicts(const CellConfig& config, const SplitPlan& plan,
                                              const std::vector<std::string>& fresh) {
  const auto is_fresh = [&fresh](const std::string& c) {
    return std::find(fresh.begin(), fresh.end(), c) != fresh.end();
  };
  std::map<std::size_t, std::vector<json>> records;  // per resumed part read, its journal's records
  std::vector<std::string> conflicts;
  for (const SplitLink& link : plan.links) {
    const std::string& owner = plan.parts[link.from].controller;
    const std::string& reader = plan.parts[link.to].controller;
    if (!is_fresh(owner) || is_fresh(reader)) continue;
    const auto gate = net::parse_gate(link.gate);
    if (!gate || gate->kind == net::GateKind::SIGNAL) continue;
    const std::string journal = part_journal_path(config.journal, reader);
    auto [read, added] = records.try_emplace(link.to);
    if (added) read->second = journal_records(journal);
    const std::int64_t changed = first_change(read->second, *gate, link.gate);
    if (changed < 0) continue;
    conflicts.push_back(base::format_compiler_style(
        {{config.file},
         "controller '" + owner + "' has no journal to resume from (" + part_journal_path(config.journal, owner) +
             "), but " + reader + "'s journal shows its gate '" + link.gate + "' applied (" + journal + ", record " +
             std::to_string(changed) + "): " + owner +
             " ran before and lost its journal, and started fresh it would do again what it did; bring its "
             "journal back, or start the whole cell afresh (without --resume-or-fresh)"}));
  }
  return conflicts;
}

}  // namespace cellnet::runtime::detail
