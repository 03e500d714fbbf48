// SPDX-License-Identifier: Apache-2.0
// Which controller runs which part and hosts which device when a cell runs split (paper Fig. 10, 11).
#include "cellnet/base/compiler_style.hpp"
#include "cellnet/runtime/split_plan.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>

#include "cellnet/ipc/gate_transport.hpp"
#include "cellnet/net/gate.hpp"
#include "cellnet/net/load.hpp"
#include "cellnet/runtime/journal_reader.hpp"

namespace cellnet::runtime {
namespace {

/// Every gate text the part's transitions read.
std::vector<std::string> gates_read(const net::Net& part) {
  std::vector<std::string> out;
  for (const auto& t : part.transitions) {
    for (const auto* list : {&t.permissive, &t.inhibitive}) {
      for (const auto& g : *list) {
        if (std::find(out.begin(), out.end(), g.text) == out.end()) out.push_back(g.text);
      }
    }
  }
  return out;
}

/// The device a signal gate `DEVICE.NAME` comes from, when DEVICE is one of the cell's.
std::string signal_device(const std::string& gate, const CellConfig& config) {
  const auto parsed = net::parse_gate(gate);
  if (!parsed || parsed->kind != net::GateKind::SIGNAL) return {};
  const auto dot = gate.find('.');
  if (dot == std::string::npos) return {};
  const std::string device = gate.substr(0, dot);
  return find_device(config.devices, device) ? device : std::string{};
}

/// True when `a` and `b` name one file (a journal keeps the absolute path a reload was given).
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return a == b || std::filesystem::equivalent(a, b, ec);
}

}  // namespace

int SplitPlan::find(const std::string& controller) const {
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].controller == controller) return static_cast<int>(i);
  }
  return -1;
}

std::string part_cell_name(const std::string& cell, const std::string& controller) {
  return cell + "." + controller;
}

std::string part_journal_path(const std::string& journal, const std::string& controller) {
  if (journal.empty()) return journal;
  const std::filesystem::path path(journal);
  return (path.parent_path() / (path.stem().string() + "." + controller + path.extension().string())).string();
}

std::vector<std::string> parts_without_records(const CellConfig& config, const SplitPlan& plan) {
  std::vector<std::string> fresh;
  for (const auto& p : plan.parts) {
    if (!journal_holds_records(part_journal_path(config.journal, p.controller))) fresh.push_back(p.controller);
  }
  return fresh;
}

SplitPlanResult plan_split(const CellConfig& config, const net::Net& net) {
  SplitPlanResult result;
  auto decomposed = analysis::decompose(net);
  if (!decomposed.ok()) {
    for (const auto& d : decomposed.diagnostics.items()) result.errors.push_back(base::format_compiler_style(d));
    return result;
  }
  analysis::Decomposition& split = *decomposed.decomposition;
  if (split.parts.size() > ipc::max_controllers) {
    result.errors.push_back(base::format_compiler_style(base::Diagnostic{
        net.where, "the net has " + std::to_string(split.parts.size()) +
                       " controllers; a split cell runs at most " + std::to_string(ipc::max_controllers)}));
    return result;
  }
  SplitPlan plan;
  for (std::size_t i = 0; i < split.parts.size(); ++i) {
    plan.parts.push_back({split.controllers[i], std::move(split.parts[i]), {}});
    // A part's journal names the net file it came from, so a resume after a reload runs the reloaded net.
    plan.parts.back().net.file = net.file;
  }

  // A device belongs to the controller whose own action places command it.
  std::map<std::string, std::size_t> host;
  for (std::size_t i = 0; i < plan.parts.size(); ++i) {
    for (const auto& p : plan.parts[i].net.places) {
      if (!p.action || analysis::is_mirror(p, plan.parts[i].controller)) continue;
      auto [it, fresh] = host.emplace(p.action->device, i);
      if (!fresh && it->second != i) {
        result.errors.push_back(base::format_compiler_style(base::Diagnostic{
            p.where,
            "device '" + p.action->device + "' serves controllers '" + plan.parts[it->second].controller +
                "' and '" + plan.parts[i].controller +
                "'; to run split, each device belongs to one controller (give it its own device entry)"}));
      }
    }
  }
  if (!result.errors.empty()) return result;
  std::vector<std::vector<std::string>> read;  // per part: the gates its transitions read
  for (const auto& p : plan.parts) read.push_back(gates_read(p.net));
  for (const auto& d : config.devices) {
    if (host.count(d.name) != 0) continue;
    std::size_t reader = 0;
    for (std::size_t i = plan.parts.size(); i-- > 0;) {
      for (const auto& g : read[i]) {
        if (signal_device(g, config) == d.name) reader = i;
      }
    }
    host[d.name] = reader;
  }
  for (const auto& d : config.devices) plan.parts[host.at(d.name)].devices.push_back(d.name);

  for (const auto& link : split.gates) {
    plan.links.push_back({link.gate, static_cast<std::size_t>(plan.find(link.from)),
                          static_cast<std::size_t>(plan.find(link.to))});
  }
  for (std::size_t i = 0; i < plan.parts.size(); ++i) {
    for (const auto& g : read[i]) {
      const std::string device = signal_device(g, config);
      if (!device.empty() && host.at(device) != i) plan.links.push_back({g, host.at(device), i});
    }
  }
  result.plan = std::move(plan);
  return result;
}

std::optional<LoadedSplit> load_split(const CellConfig& config, std::ostream& err) {
  auto loaded = net::load_net(config.net);
  if (!loaded.ok()) {
    err << base::format_compiler_style(loaded.diagnostics);
    return std::nullopt;
  }
  auto planned = plan_split(config, *loaded.net);
  if (!planned.plan) {
    for (const auto& e : planned.errors) err << e << "\n";
    return std::nullopt;
  }
  return LoadedSplit{std::move(*loaded.net), std::move(*planned.plan)};
}

std::optional<LoadedSplit> load_split_to_resume(CellConfig& config, const std::string& part, bool resume,
                                                std::ostream& log, std::ostream& err) {
  auto split = load_split(config, err);
  if (!split || !resume || config.journal.empty()) return split;
  // A reload keeps the controllers and their order, so the cell file's split names every part's journal.
  std::set<std::string> journaled;
  for (const auto& p : split->plan.parts) {
    if (!part.empty() && p.controller != part) continue;
    const std::string file = journal_net_file(part_journal_path(config.journal, p.controller));
    if (!file.empty()) journaled.insert(file);
  }
  if (journaled.size() > 1) {
    std::string files;
    for (const auto& f : journaled) files += (files.empty() ? "" : ", ") + f;
    err << base::format_compiler_style({{config.file}, "the split cell's part journals were written for different "
                                                       "nets (" + files + "): a reload failed part-way; resume "
                                                       "each part with --part, or start afresh"})
        << "\n";
    return std::nullopt;
  }
  if (journaled.empty() || same_file(*journaled.begin(), config.net)) return split;
  log << "resuming net " << *journaled.begin() << ", the one the part journals were written for (reloaded on-line), "
      << "not the configuration's " << config.net << "\n";
  config.net = *journaled.begin();
  return load_split(config, err);
}

}  // namespace cellnet::runtime
