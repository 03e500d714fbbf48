// SPDX-License-Identifier: Apache-2.0
// Reads the YAML net format (documented in nets/README.md) into a Net, keeping every node's line and column.
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include "cellnet/net/load.hpp"
#include "cellnet/base/paths.hpp"
#include "cellnet/base/yaml_marks.hpp"
#include "cellnet/net/condition.hpp"
#include "cellnet/net/io/yaml_reader.hpp"

namespace cellnet::net {
namespace {

class YamlNetParser {
 public:
  YamlNetParser(std::string file, base::Diagnostics& diagnostics) : file_(std::move(file)), diag_(diagnostics) {}

  std::optional<Net> parse_document(const YAML::Node& root) {
    if (!root.IsMap()) {
      diag_.error(loc(root), "a net file is a mapping with `places:` and `transitions:`");
      return std::nullopt;
    }
    Net net;
    net.file = file_;
    net.where = loc(root);
    net.name = std::filesystem::path(file_).stem().string();
    check_keys(root, "net file", {"net", "semantics", "arbitration", "interface", "cycle", "places", "transitions",
                                    "variables", "properties", "derived", "layout"});
    if (auto n = root["net"]) {
      if (auto s = scalar(n, "`net`")) net.name = *s;
    }
    if (auto n = root["semantics"]) {
      if (auto s = scalar(n, "`semantics`")) {
        if (auto sem = parse_semantics(*s)) {
          net.semantics = *sem;
          net.semantics_given = true;
        } else {
          diag_.error(loc(n), "unknown semantics '" + *s + "' (expected ce or pt)");
        }
      }
    }
    if (auto n = root["arbitration"]) parse_arbitration(n, net);
    if (auto n = root["interface"]) net.interface = parse_interface(n);
    if (auto n = root["cycle"]) {
      if (auto s = scalar(n, "`cycle` (the id of a transition)")) {
        net.cycle = *s;
        net.cycle_where = loc(n);
      }
    }
    list(root["places"], "`places` must be a list", [&](const YAML::Node& item) {
      if (auto p = parse_place(item)) net.places.push_back(std::move(*p));
    });
    list(root["transitions"], "`transitions` must be a list", [&](const YAML::Node& item) {
      if (auto t = parse_transition(item)) net.transitions.push_back(std::move(*t));
    });
    list(root["variables"], "`variables` must be a list of {name, doubles, mutex | writer}", [&](const YAML::Node& item) {
      if (auto v = parse_variable(item)) net.variables.push_back(std::move(*v));
    });
    list(root["properties"], "`properties` must be a list of {name: N, never|always|reachable: CONDITION}",
         [&](const YAML::Node& item) {
           if (auto p = parse_property(item)) net.properties.push_back(std::move(*p));
         });
    if (auto n = root["derived"]) parse_derived(n, net);
    if (auto n = root["layout"]) parse_layout(n, net);
    return net;
  }

 private:
  /// `layout: {ID: [x, y], ...}`: the names are checked after expansion (they may name a subnet's elements).
  void parse_layout(const YAML::Node& n, Net& net) {
    if (!n.IsMap()) {
      diag_.error(loc(n), "`layout` must be a mapping of place and transition ids to positions (ID: [x, y])");
      return;
    }
    for (const auto& kv : n) {
      const auto id = scalar(kv.first, "layout id");
      const auto at = position(kv.second);
      if (id && at) net.layout.push_back({*id, *at, loc(kv.first)});
    }
  }

  /// `derived: {NAME: EXPRESSION, ...}`: each expression's syntax is checked here, its names after expansion.
  void parse_derived(const YAML::Node& n, Net& net) {
    if (!n.IsMap()) {
      diag_.error(loc(n), "`derived` must be a mapping of signal names to expressions (NAME: \"a and not b\")");
      return;
    }
    for (const auto& kv : n) {
      DerivedSignalDecl d;
      d.where = loc(kv.first);
      const auto name = scalar(kv.first, "derived signal name");
      const auto text = scalar(kv.second, "the expression of a derived signal");
      if (!name || !text) continue;
      d.name = *name;
      d.expression = *text;
      d.text_at = loc(kv.second);
      if (kv.second.Tag() == "!") ++d.text_at.column;  // a quoted scalar's mark is its opening quote
      if (!parse_condition(d.expression, d.text_at, diag_)) continue;
      net.derived.push_back(std::move(d));
    }
  }

  /// Calls `each` for every item of an optional top-level list; a node that is not a list is an error.
  template <typename Each>
  void list(const YAML::Node& n, const char* not_a_list, Each each) {
    if (!n) return;
    if (!n.IsSequence()) {
      diag_.error(loc(n), not_a_list);
      return;
    }
    for (const auto& item : n) each(item);
  }

  std::optional<SharedVariable> parse_variable(const YAML::Node& n) {
    if (!n.IsMap()) {
      diag_.error(loc(n), "a shared variable is a mapping {name: N, doubles: K, mutex: PLACE} or {..., writer: DEVICE}");
      return std::nullopt;
    }
    check_keys(n, "shared variable", {"name", "doubles", "mutex", "writer"});
    SharedVariable v;
    v.where = loc(n);
    if (auto name = n["name"]) {
      if (auto s = scalar(name, "variable `name`")) v.name = *s;
    } else {
      diag_.error(loc(n), "shared variable has no `name`");
    }
    if (auto d = n["doubles"]) {
      if (auto k = count(d, "`doubles`")) v.doubles = *k;
    } else {
      diag_.error(loc(n), "shared variable '" + v.name + "' has no `doubles` (its size in numbers)");
    }
    if (auto m = n["mutex"]) {
      if (auto s = scalar(m, "`mutex`")) v.mutex = *s;
    }
    if (auto w = n["writer"]) {
      if (auto s = scalar(w, "`writer`")) v.writer = *s;
    }
    if (v.mutex.empty() == v.writer.empty()) {
      diag_.error(loc(n), "shared variable '" + v.name + "' needs exactly one of `mutex: PLACE` or `writer: DEVICE`");
    }
    return v;
  }

  /// One entry of `properties:`; its condition is parsed here (syntax), its names bound after expansion (load.cpp).
  std::optional<PropertyDecl> parse_property(const YAML::Node& n) {
    if (!n.IsMap()) {
      diag_.error(loc(n), "a property is a mapping {name: N, never|always|reachable: CONDITION}");
      return std::nullopt;
    }
    check_keys(n, "property", {"name", "never", "always", "reachable"});
    PropertyDecl p;
    p.where = loc(n);
    if (auto name = n["name"]) {
      if (auto s = scalar(name, "property `name`")) p.name = *s;
    } else {
      diag_.error(loc(n), "property has no `name`");
    }
    int kinds = 0;
    for (const PropertyKind kind : {PropertyKind::NEVER, PropertyKind::ALWAYS, PropertyKind::REACHABLE}) {
      const YAML::Node c = n[to_string(kind)];
      if (!c) continue;
      ++kinds;
      p.kind = kind;
      auto text = scalar(c, std::string("`") + to_string(kind) + "`");
      if (!text) return std::nullopt;
      p.condition = *text;
      p.text_at = loc(c);
      // A quoted scalar's mark is its opening quote; the text starts one column later.
      if (c.Tag() == "!") ++p.text_at.column;
    }
    if (kinds != 1) {
      diag_.error(loc(n), "property '" + p.name + "' needs exactly one of `never:`, `always:` or `reachable:`");
      return std::nullopt;
    }
    if (!parse_condition(p.condition, p.text_at, diag_)) return std::nullopt;
    return p;
  }

  base::SourceLocation loc(const YAML::Node& n) const { return base::yaml_location(file_, n); }

  void check_keys(const YAML::Node& map, const std::string& what, std::initializer_list<const char*> allowed) {
    base::check_keys(file_, map, what, allowed, diag_);
  }

  std::optional<std::string> scalar(const YAML::Node& n, const std::string& what) {
    if (!n.IsScalar()) {
      diag_.error(loc(n), what + " must be a single value");
      return std::nullopt;
    }
    return n.Scalar();
  }

  std::optional<std::uint32_t> count(const YAML::Node& n, const std::string& what) {
    auto s = scalar(n, what);
    if (!s) return std::nullopt;
    std::uint32_t value = 0;
    const char* first = s->data();
    const char* last = first + s->size();
    auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec != std::errc{} || ptr != last) {
      diag_.error(loc(n), what + " must be a whole number from 0 to 4294967294, not '" + *s + "'");
      return std::nullopt;
    }
    if (value == UNBOUNDED) {
      diag_.error(loc(n), what + " is too large");
      return std::nullopt;
    }
    return value;
  }

  std::optional<double> number(const YAML::Node& n, const std::string& what) {
    auto s = scalar(n, what);
    if (!s) return std::nullopt;
    std::istringstream in(*s);
    in.imbue(std::locale::classic());
    double value = 0;
    in >> value;
    if (in.fail() || !in.eof() || !std::isfinite(value)) {
      diag_.error(loc(n), what + " must be a number, not '" + *s + "'");
      return std::nullopt;
    }
    return value;
  }

  std::optional<bool> boolean(const YAML::Node& n, const std::string& what) {
    auto s = scalar(n, what);
    if (!s) return std::nullopt;
    if (*s == "true" || *s == "yes" || *s == "on") return true;
    if (*s == "false" || *s == "no" || *s == "off") return false;
    diag_.error(loc(n), what + " must be true or false, not '" + *s + "'");
    return std::nullopt;
  }

  std::optional<Position> position(const YAML::Node& n) {
    if (!n.IsSequence() || n.size() != 2) {
      diag_.error(loc(n), "`position` must be a list of two numbers [x, y]");
      return std::nullopt;
    }
    auto x = number(n[0], "position x");
    auto y = number(n[1], "position y");
    if (!x || !y) return std::nullopt;
    return Position{*x, *y};
  }

  std::string path(const YAML::Node& n, const std::string& what) {
    auto s = scalar(n, what);
    if (!s) return {};
    if (s->empty()) {
      diag_.error(loc(n), what + " is empty");
      return {};
    }
    return base::resolve_relative(file_, *s);
  }

  void parse_arbitration(const YAML::Node& n, Net& net) {
    // yaml-cpp nodes are references: assigning one node to another overwrites the document, so the
    // policy node is chosen once, never reassigned.
    const YAML::Node policy_node = n.IsMap() ? n["policy"] : n;
    if (n.IsMap()) {
      check_keys(n, "`arbitration`", {"policy", "seed"});
      if (auto seed = n["seed"]) {
        if (auto v = count(seed, "`seed`")) net.seed = *v;
      }
      if (!policy_node) return;
    }
    if (auto s = scalar(policy_node, "`policy`")) {
      if (auto p = parse_policy(*s)) {
        net.policy = *p;
      } else {
        diag_.error(loc(policy_node),
                    "unknown arbitration policy '" + *s + "' (expected first, round-robin, random or external)");
      }
    }
  }

  std::vector<std::string> id_list(const YAML::Node& n, const std::string& what) {
    std::vector<std::string> out;
    if (n.IsScalar()) {
      out.push_back(n.Scalar());
      return out;
    }
    if (!n.IsSequence()) {
      diag_.error(loc(n), what + " must be a list of place ids");
      return out;
    }
    for (const auto& item : n) {
      if (auto s = scalar(item, what + " entry")) out.push_back(*s);
    }
    return out;
  }

  std::optional<Interface> parse_interface(const YAML::Node& n) {
    if (!n.IsMap()) {
      diag_.error(loc(n), "`interface` must be a mapping with `entry` and `exit`");
      return std::nullopt;
    }
    check_keys(n, "`interface`", {"entry", "exit"});
    Interface iface;
    iface.where = loc(n);
    if (auto e = n["entry"]) iface.entry = id_list(e, "`interface.entry`");
    if (auto e = n["exit"]) iface.exit = id_list(e, "`interface.exit`");
    if (iface.entry.empty() || iface.exit.empty()) {
      diag_.error(loc(n), "`interface` needs at least one `entry` and one `exit` place");
    }
    return iface;
  }

  std::optional<ActionBinding> parse_action(const YAML::Node& n) {
    if (!n.IsMap()) {
      diag_.error(loc(n), "`action` must be a mapping with at least `device` and `command`");
      return std::nullopt;
    }
    check_keys(n, "`action`", {"device", "command", "program", "positions", "params", "timeout", "alarm"});
    ActionBinding a;
    a.where = loc(n);
    if (auto d = n["device"]) {
      if (auto s = scalar(d, "`device`")) a.device = *s;
    }
    if (auto c = n["command"]) {
      if (auto s = scalar(c, "`command`")) a.command = *s;
    }
    if (a.device.empty()) diag_.error(loc(n), "`action` needs a `device`");
    if (a.command.empty()) diag_.error(loc(n), "`action` needs a `command`");
    if (auto p = n["program"]) a.program = path(p, "`program`");
    if (auto p = n["positions"]) a.positions = path(p, "`positions`");
    if (auto p = n["params"]) {
      if (!p.IsMap()) {
        diag_.error(loc(p), "`params` must be a mapping of names to values");
      } else {
        for (const auto& kv : p) {
          auto key = scalar(kv.first, "parameter name");
          auto value = scalar(kv.second, "parameter '" + (key ? *key : std::string{}) + "'");
          if (key && value) a.params[*key] = *value;
        }
      }
    }
    if (auto t = n["timeout"]) {
      if (auto v = number(t, "`timeout`")) {
        if (*v <= 0) {
          diag_.error(loc(t), "`timeout` must be a positive number of seconds");
        } else {
          a.timeout_s = *v;
        }
      }
    }
    if (auto al = n["alarm"]) {
      if (auto s = scalar(al, "`alarm`")) a.alarm = *s;
    }
    return a;
  }

  std::optional<Place> parse_place(const YAML::Node& n) {
    Place p;
    p.where = loc(n);
    if (n.IsScalar()) {
      p.id = n.Scalar();
      return p;
    }
    if (!n.IsMap()) {
      diag_.error(loc(n), "a place is an id or a mapping with `id:`");
      return std::nullopt;
    }
    check_keys(n, "place",
               {"id", "label", "tokens", "capacity", "action", "subnet", "controller", "mutex", "position",
                "on_alarm"});
    auto id = n["id"];
    if (!id) {
      diag_.error(loc(n), "place has no `id`");
      return std::nullopt;
    }
    if (auto s = scalar(id, "place `id`")) p.id = *s;
    if (auto l = n["label"]) {
      if (auto s = scalar(l, "`label`")) p.label = *s;
    }
    if (auto t = n["tokens"]) {
      if (auto v = count(t, "`tokens`")) p.tokens = *v;
    }
    if (auto c = n["capacity"]) {
      if (c.IsScalar() && c.Scalar() == "unbounded") {
        p.capacity = UNBOUNDED;
      } else if (auto v = count(c, "`capacity`")) {
        p.capacity = *v;
      }
    }
    if (auto a = n["action"]) p.action = parse_action(a);
    if (auto s = n["subnet"]) p.subnet = path(s, "`subnet`");
    if (auto c = n["controller"]) {
      if (auto s = scalar(c, "`controller`")) p.controller = *s;
    }
    if (auto m = n["mutex"]) {
      if (auto v = boolean(m, "`mutex`")) p.mutex = *v;
    }
    if (auto pos = n["position"]) p.position = position(pos);
    if (auto o = n["on_alarm"]) on_alarm(o, p);
    return p;
  }

  /// `on_alarm: net | stop_cell` of a place: only an action place raises alarms, so only it takes one.
  void on_alarm(const YAML::Node& n, Place& p) {
    const auto s = scalar(n, "`on_alarm`");
    if (!s) return;
    OnAlarm value = OnAlarm::DEFAULT;
    if (*s == "net") {
      value = OnAlarm::NET;
    } else if (*s == "stop_cell") {
      value = OnAlarm::STOP_CELL;
    } else {
      diag_.error(loc(n), "unknown `on_alarm` '" + *s + "' (expected net or stop_cell)");
      return;
    }
    if (!p.action) {
      diag_.error(loc(n), "`on_alarm` on place '" + p.id +
                              "', which has no `action`: only an action place raises alarms (failed:, timeout:)");
      return;
    }
    p.action->on_alarm = value;
  }

  std::vector<Arc> arcs(const YAML::Node& n, const std::string& what) {
    std::vector<Arc> out;
    auto one = [&](const YAML::Node& item) {
      Arc arc;
      arc.where = loc(item);
      if (item.IsScalar()) {
        arc.place = item.Scalar();
        out.push_back(arc);
        return;
      }
      if (!item.IsMap()) {
        diag_.error(loc(item), what + " entry must be a place id or {place: ID, weight: N}");
        return;
      }
      check_keys(item, what + " arc", {"place", "weight"});
      auto place = item["place"];
      if (!place) {
        diag_.error(loc(item), what + " arc has no `place`");
        return;
      }
      if (auto s = scalar(place, "arc `place`")) arc.place = *s;
      if (auto w = item["weight"]) {
        if (auto v = count(w, "arc `weight`")) arc.weight = *v;
      }
      out.push_back(arc);
    };
    if (n.IsSequence()) {
      for (const auto& item : n) one(item);
    } else {
      one(n);
    }
    return out;
  }

  std::vector<GateRef> gates(const YAML::Node& n, const std::string& what) {
    std::vector<GateRef> out;
    auto one = [&](const YAML::Node& item) {
      if (auto s = scalar(item, what + " gate")) out.push_back(GateRef{*s, loc(item)});
    };
    if (n.IsSequence()) {
      for (const auto& item : n) one(item);
    } else {
      one(n);
    }
    return out;
  }

  std::optional<Transition> parse_transition(const YAML::Node& n) {
    if (!n.IsMap()) {
      diag_.error(loc(n), "a transition is a mapping with `id:`");
      return std::nullopt;
    }
    check_keys(n, "transition",
               {"id", "label", "in", "out", "read", "permissive", "inhibitive", "priority", "controller",
                "position"});
    Transition t;
    t.where = loc(n);
    auto id = n["id"];
    if (!id) {
      diag_.error(loc(n), "transition has no `id`");
      return std::nullopt;
    }
    if (auto s = scalar(id, "transition `id`")) t.id = *s;
    if (auto l = n["label"]) {
      if (auto s = scalar(l, "`label`")) t.label = *s;
    }
    if (auto a = n["in"]) t.inputs = arcs(a, "`in`");
    if (auto a = n["out"]) t.outputs = arcs(a, "`out`");
    if (auto a = n["read"]) t.reads = arcs(a, "`read`");
    if (auto g = n["permissive"]) t.permissive = gates(g, "permissive");
    if (auto g = n["inhibitive"]) t.inhibitive = gates(g, "inhibitive");
    if (auto p = n["priority"]) {
      auto s = scalar(p, "`priority`");
      int value = 0;
      if (s) {
        auto [ptr, ec] = std::from_chars(s->data(), s->data() + s->size(), value);
        if (ec != std::errc{} || ptr != s->data() + s->size()) {
          diag_.error(loc(p), "`priority` must be a whole number, not '" + *s + "'");
        } else {
          t.priority = value;
        }
      }
    }
    if (auto c = n["controller"]) {
      if (auto s = scalar(c, "`controller`")) t.controller = *s;
    }
    if (auto pos = n["position"]) t.position = position(pos);
    return t;
  }

  std::string file_;
  base::Diagnostics& diag_;
};

}  // namespace

LoadResult parse_net_yaml(std::string_view text, const std::string& file) {
  LoadResult result;
  try {
    YAML::Node root = YAML::Load(std::string{text});
    if (!root || root.IsNull()) {
      result.diagnostics.error(base::SourceLocation{file, 1, 1}, "the file is empty; a net needs `places:` and `transitions:`");
      return result;
    }
    YamlNetParser parser(file, result.diagnostics);
    result.net = parser.parse_document(root);
  } catch (const YAML::Exception& e) {
    result.diagnostics.error(base::exception_location(file, e), "YAML: " + e.msg);
    result.net.reset();
  }
  return result;
}

}  // namespace cellnet::net
