// SPDX-License-Identifier: Apache-2.0
// The composition index (what `cellnet export --split-by controller` writes beside the parts) and the
// composition of the parts into one net.
#include "cellnet/analysis/composition.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "cellnet/net/load.hpp"
#include "cellnet/base/paths.hpp"
#include "cellnet/base/quote.hpp"
#include "cellnet/base/yaml_marks.hpp"
#include "cellnet/net/validate.hpp"

namespace cellnet::analysis {
namespace {

/// A YAML scalar in double quotes (ids may hold '/', gates ':').
std::string quoted(const std::string& s) { return base::double_quoted(s); }

}  // namespace

std::string to_composition_yaml(const std::string& name, const std::string& original,
                                const std::vector<CompositionPart>& parts, const std::vector<GateLink>& gates) {
  std::ostringstream out;
  out << "# Written by `cellnet export --split-by controller`: one net per controller, composed again by\n"
         "# `cellnet analyze --composed` (which checks it against `original`). A place of a part whose\n"
         "# controller is not the part's is a mirror: its owner runs it, the part only reads it through gates.\n";
  out << "composition: " << quoted(name) << "\n";
  if (!original.empty()) out << "original: " << quoted(original) << "\n";
  out << "parts:\n";
  for (const auto& p : parts) out << "  - {controller: " << quoted(p.controller) << ", net: " << quoted(p.net) << "}\n";
  out << "gates:                 # internal gate signals between controllers: messages at run time\n";
  if (gates.empty()) out << "  []\n";
  for (const auto& g : gates) {
    out << "  - {gate: " << quoted(g.gate) << ", from: " << quoted(g.from) << ", to: " << quoted(g.to) << "}\n";
  }
  return out.str();
}

std::optional<net::Net> compose(const std::vector<net::Net>& parts, const std::vector<std::string>& controllers,
                           const std::string& name, base::Diagnostics& diagnostics) {
  net::Net out;
  out.name = name;
  if (!parts.empty()) {
    out.semantics = parts.front().semantics;
    out.semantics_given = true;
    out.policy = parts.front().policy;
    out.seed = parts.front().seed;
  }
  const std::set<std::string> known(controllers.begin(), controllers.end());
  std::map<std::string, const net::Place*> owned;
  std::map<std::string, const net::Transition*> transitions;
  std::vector<const net::Place*> mirrors;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const net::Net& part = parts[i];
    const std::string& c = controllers[i];
    if (part.semantics != out.semantics) {
      diagnostics.error(part.where, "part '" + c + "' uses semantics " + to_string(part.semantics) + ", the first part " +
                                        to_string(out.semantics) + "; a composition needs one");
    }
    for (const auto& p : part.places) {
      if (is_mirror(p, c)) {
        mirrors.push_back(&p);
        continue;
      }
      if (auto [it, fresh] = owned.emplace(p.id, &p); !fresh) {
        diagnostics.error(p.where, "place '" + p.id + "' is defined by two parts (also at " + it->second->where.file + ")");
        continue;
      }
      out.places.push_back(p);
    }
    for (const auto& t : part.transitions) {
      if (auto [it, fresh] = transitions.emplace(t.id, &t); !fresh) {
        diagnostics.error(t.where, "transition '" + t.id + "' is defined by two parts (also at " +
                                       it->second->where.file + ")");
        continue;
      }
      out.transitions.push_back(t);
    }
  }
  for (const net::Place* m : mirrors) {
    if (owned.count(m->id) != 0) continue;
    diagnostics.error(m->where, "place '" + m->id + "' belongs to controller '" + m->controller + "', but " +
                                    (known.count(m->controller) != 0 ? "that part does not define it"
                                                                     : "no part of the composition runs that controller"));
  }
  if (!diagnostics.ok()) return std::nullopt;
  diagnostics.append(validate(out));
  if (!diagnostics.ok()) return std::nullopt;
  return out;
}

CompositionLoad load_composition(const std::string& path) {
  CompositionLoad result;
  std::string file = path;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) file = (std::filesystem::path(path) / COMPOSITION_INDEX).string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    result.diagnostics.error({file, 0, 0}, "cannot open the composition index (written by `cellnet export "
                                           "--split-by controller -o DIR`)");
    return result;
  } catch (const YAML::Exception& e) {
    result.diagnostics.error(base::exception_location(file, e), "YAML: " + e.msg);
    return result;
  }
  if (!root.IsMap()) {
    result.diagnostics.error({file, 1, 1}, "a composition index is a map with `composition:` and `parts:`");
    return result;
  }
  base::check_keys(file, root, "a composition index", {"composition", "original", "parts", "gates"},
                     result.diagnostics);
  const std::string name = root["composition"] && root["composition"].IsScalar() ? root["composition"].Scalar()
                                                                                  : std::filesystem::path(file).stem().string();
  const YAML::Node parts = root["parts"];
  if (!parts || !parts.IsSequence() || parts.size() == 0) {
    result.diagnostics.error(base::yaml_location(file, parts ? parts : root),
                             "`parts:` must list the parts, each {controller: NAME, net: FILE}");
    return result;
  }
  std::vector<net::Net> nets;
  std::vector<std::string> controllers;
  for (const auto& item : parts) {
    if (!item.IsMap() || !item["controller"] || !item["net"] || !item["controller"].IsScalar() || !item["net"].IsScalar()) {
      result.diagnostics.error(base::yaml_location(file, item), "a part is {controller: NAME, net: FILE}");
      continue;
    }
    base::check_keys(file, item, "a part", {"controller", "net"}, result.diagnostics);
    CompositionPart part{item["controller"].Scalar(), item["net"].Scalar()};
    auto loaded = net::load_net(base::resolve_relative(file, part.net));
    result.diagnostics.append(loaded.diagnostics);
    if (!loaded.net) continue;
    nets.push_back(std::move(*loaded.net));
    controllers.push_back(part.controller);
    result.parts.push_back(std::move(part));
  }
  if (const YAML::Node original = root["original"]) {
    if (!original.IsScalar()) {
      result.diagnostics.error(base::yaml_location(file, original), "`original:` is the path of the net that was split");
    } else {
      auto loaded = net::load_net(base::resolve_relative(file, original.Scalar()));
      result.diagnostics.append(loaded.diagnostics);
      result.original = std::move(loaded.net);
    }
  }
  if (!result.diagnostics.ok()) return result;
  result.composed = compose(nets, controllers, name, result.diagnostics);
  return result;
}

}  // namespace cellnet::analysis
