// SPDX-License-Identifier: Apache-2.0
// Reads PNML place/transition nets (ISO/IEC 15909-2) into a Net; every problem as FILE:LINE:COL: message.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <locale>
#include <map>
#include <unordered_map>
#include <sstream>

#include "cellnet/base/text_file.hpp"
#include "cellnet/net/io/pnml_reader.hpp"
#include "cellnet/base/paths.hpp"
#include "io/xml_reader.hpp"

namespace cellnet::net {
namespace {

using detail::XmlElement;

constexpr std::size_t MAX_PNML_BYTES = 64U * 1024U * 1024U;

std::string trim(std::string_view s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (b < e && space(s[b])) ++b;
  while (e > b && space(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

/// The `<text>` of a PNML label (`<name>`, `<initialMarking>`, `<inscription>`), trimmed.
std::optional<std::string> label_text(const XmlElement* label) {
  if (label == nullptr) return std::nullopt;
  const XmlElement* t = label->child("text");
  if (t == nullptr) return std::nullopt;
  return trim(t->text);
}

class PnmlParser {
 public:
  PnmlParser(std::string file, base::Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}

  std::optional<Net> parse(const XmlElement& root) {
    if (root.name != "pnml") {
      error(root, "the root element is <" + root.name + ">, expected <pnml>");
      return std::nullopt;
    }
    const XmlElement* net_el = nullptr;
    int nets = 0;
    for (const auto& c : root.children) {
      if (c.name == "net") {
        ++nets;
        if (net_el == nullptr) net_el = &c;
      }
    }
    if (net_el == nullptr) {
      error(root, "<pnml> holds no <net>");
      return std::nullopt;
    }
    if (nets > 1) {
      error(root, "<pnml> holds " + std::to_string(nets) + " nets; cellnet reads one net per file");
      return std::nullopt;
    }
    Net net;
    net.file = file_;
    net.where = where(*net_el);
    net.semantics = Semantics::PT;
    net.semantics_given = false;
    if (const std::string* type = net_el->attribute("type")) {
      const bool pt = type->find("ptnet") != std::string::npos;
      if (!pt) {
        const bool coloured = type->find("symmetricnet") != std::string::npos ||
                              type->find("highlevelnet") != std::string::npos ||
                              type->find("colored") != std::string::npos ||
                              type->find("coloured") != std::string::npos;
        error(*net_el, coloured ? "coloured (high-level or symmetric) nets are not supported; "
                                  "cellnet reads place/transition nets (type ...ptnet)"
                                : "net type '" + *type + "' is not a place/transition net (expected ...ptnet)");
        return std::nullopt;
      }
    }
    if (const std::string* id = net_el->attribute("id")) net.name = *id;
    if (auto n = label_text(net_el->child("name")); n && !n->empty()) net.name = *n;
    for (const auto& c : net_el->children) {
      if (c.name == "page") {
        collect(c, net, 1);
      } else if (c.name == "toolspecific") {
        net_toolspecific(c, net);
      } else if (c.name == "declaration") {
        error(c, "<declaration> belongs to coloured nets, which are not supported");
      } else if (c.name == "place" || c.name == "transition" || c.name == "arc") {
        error(c, "<" + c.name + "> must be inside a <page>");
      }
    }
    resolve_arcs(net);
    return net;
  }

 private:
  struct PendingArc {
    const XmlElement* element;
    std::string source;
    std::string target;
    std::uint32_t weight;
  };

  base::SourceLocation where(const XmlElement& e) const { return base::SourceLocation{file_, e.line, e.column}; }
  void error(const XmlElement& e, const std::string& message) { diag_.error(where(e), message); }

  std::optional<std::uint32_t> count(const XmlElement& e, const std::string& text, const std::string& what,
                                     bool allow_zero) {
    std::int64_t value = 0;
    const char* first = text.data();
    const char* last = first + text.size();
    if (!text.empty() && *first == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range) {
      error(e, what + " '" + text + "' is too large");
      return std::nullopt;
    }
    if (ec != std::errc{} || ptr != last || text.empty()) {
      error(e, what + " must be a whole number, not '" + text + "'");
      return std::nullopt;
    }
    if (value < 0) {
      error(e, "negative " + what + " " + text);
      return std::nullopt;
    }
    if (value == 0 && !allow_zero) {
      error(e, what + " 0; it must be at least 1");
      return std::nullopt;
    }
    if (value >= static_cast<std::int64_t>(UNBOUNDED)) {
      error(e, what + " '" + text + "' is too large");
      return std::nullopt;
    }
    return static_cast<std::uint32_t>(value);
  }

  std::optional<double> number(const XmlElement& e, const std::string* text, const std::string& what) {
    if (text == nullptr) {
      error(e, what + " is missing");
      return std::nullopt;
    }
    std::istringstream in(*text);
    in.imbue(std::locale::classic());
    double value = 0;
    in >> value;
    if (in.fail() || !(in >> std::ws).eof() || !std::isfinite(value)) {
      error(e, what + " must be a number, not '" + *text + "'");
      return std::nullopt;
    }
    return value;
  }

  std::optional<Position> position(const XmlElement& node) {
    const XmlElement* g = node.child("graphics");
    if (g == nullptr) return std::nullopt;
    const XmlElement* p = g->child("position");
    if (p == nullptr) return std::nullopt;
    auto x = number(*p, p->attribute("x"), "position x");
    auto y = number(*p, p->attribute("y"), "position y");
    if (!x || !y) return std::nullopt;
    return Position{*x, *y};
  }

  std::optional<std::string> node_id(const XmlElement& e) {
    const std::string* id = e.attribute("id");
    if (id == nullptr || id->empty()) {
      error(e, "<" + e.name + "> has no id");
      return std::nullopt;
    }
    if (auto [it, fresh] = node_line_.emplace(*id, e.line); !fresh) {
      error(e, "duplicate id '" + *id + "' (first used on line " + std::to_string(it->second) + ")");
      return std::nullopt;
    }
    return *id;
  }

  static bool is_cellnet_tool(const XmlElement& e) {
    const std::string* tool = e.attribute("tool");
    return tool != nullptr && *tool == "cellnet";
  }

  std::optional<bool> boolean(const XmlElement& e, const std::string& what) {
    const std::string v = trim(e.text);
    if (v == "true") return true;
    if (v == "false") return false;
    error(e, what + " must be true or false, not '" + v + "'");
    return std::nullopt;
  }

  void collect(const XmlElement& page, Net& net, int depth) {
    if (page.attribute("id") != nullptr) node_id(page);
    for (const auto& c : page.children) {
      if (c.name == "page") {
        collect(c, net, depth + 1);
      } else if (c.name == "place") {
        place(c, net);
      } else if (c.name == "transition") {
        transition(c, net);
      } else if (c.name == "arc") {
        arc(c);
      } else if (c.name == "referencePlace" || c.name == "referenceTransition") {
        reference(c);
      }
    }
  }

  void reference(const XmlElement& e) {
    auto id = node_id(e);
    const std::string* ref = e.attribute("ref");
    if (!id) return;
    if (ref == nullptr || ref->empty()) {
      error(e, "<" + e.name + "> '" + *id + "' has no ref");
      return;
    }
    references_[*id] = {*ref, e.line};
  }

  void place(const XmlElement& e, Net& net) {
    auto id = node_id(e);
    if (!id) return;
    Place p;
    p.id = *id;
    p.where = where(e);
    if (e.child("type") != nullptr || e.child("hlinitialMarking") != nullptr) {
      error(e, "place '" + p.id + "' has a sort or a high-level marking: coloured nets are not supported");
    }
    if (auto n = label_text(e.child("name")); n && *n != p.id) p.label = *n;
    if (const XmlElement* m = e.child("initialMarking")) {
      if (auto text = label_text(m)) {
        if (auto v = count(*m, *text, "initial marking", true)) p.tokens = *v;
      } else {
        error(*m, "<initialMarking> of place '" + p.id + "' has no <text>");
      }
    }
    p.position = position(e);
    for (const auto& c : e.children) {
      if (c.name == "toolspecific" && is_cellnet_tool(c)) place_toolspecific(c, p);
    }
    places_.emplace(p.id, net.places.size());
    net.places.push_back(std::move(p));
  }

  void place_toolspecific(const XmlElement& ts, Place& p) {
    for (const auto& c : ts.children) {
      if (c.name == "capacity") {
        const std::string v = trim(c.text);
        if (v == "unbounded") {
          p.capacity = UNBOUNDED;
        } else if (auto n = count(c, v, "capacity", false)) {
          p.capacity = *n;
        }
      } else if (c.name == "controller") {
        p.controller = trim(c.text);
      } else if (c.name == "mutex") {
        if (auto b = boolean(c, "<mutex>")) p.mutex = *b;
      } else if (c.name == "subnet") {
        p.subnet = base::resolve_relative(file_, trim(c.text));
      } else if (c.name == "action") {
        p.action = action(c);
      } else {
        error(c, "unknown element <" + c.name + "> in the cellnet data of place '" + p.id + "'");
      }
    }
  }

  std::optional<ActionBinding> action(const XmlElement& e) {
    ActionBinding a;
    a.where = where(e);
    for (const auto& [k, v] : e.attributes) {
      if (k == "device") {
        a.device = v;
      } else if (k == "command") {
        a.command = v;
      } else if (k == "program") {
        a.program = base::resolve_relative(file_, v);
      } else if (k == "positions") {
        a.positions = base::resolve_relative(file_, v);
      } else if (k == "alarm") {
        a.alarm = v;
      } else if (k == "on_alarm") {
        if (v == "net") {
          a.on_alarm = OnAlarm::NET;
        } else if (v == "stop_cell") {
          a.on_alarm = OnAlarm::STOP_CELL;
        } else {
          error(e, "unknown on_alarm '" + v + "' of <action> (expected net or stop_cell)");
        }
      } else if (k == "timeout") {
        auto t = number(e, &v, "action timeout");
        if (t && *t <= 0) {
          error(e, "action timeout must be a positive number of seconds");
        } else if (t) {
          a.timeout_s = *t;
        }
      } else {
        error(e, "unknown attribute '" + k + "' of <action>");
      }
    }
    if (a.device.empty() || a.command.empty()) {
      error(e, "<action> needs a device and a command");
      return std::nullopt;
    }
    for (const auto& c : e.children) {
      if (c.name != "param") {
        error(c, "unknown element <" + c.name + "> in <action>");
        continue;
      }
      const std::string* k = c.attribute("name");
      const std::string* v = c.attribute("value");
      if (k == nullptr || v == nullptr) {
        error(c, "<param> needs name and value");
        continue;
      }
      a.params[*k] = *v;
    }
    return a;
  }

  void transition(const XmlElement& e, Net& net) {
    auto id = node_id(e);
    if (!id) return;
    Transition t;
    t.id = *id;
    t.where = where(e);
    if (e.child("condition") != nullptr) {
      error(e, "transition '" + t.id + "' has a guard: coloured nets are not supported");
    }
    if (auto n = label_text(e.child("name")); n && *n != t.id) t.label = *n;
    t.position = position(e);
    for (const auto& c : e.children) {
      if (c.name == "toolspecific" && is_cellnet_tool(c)) transition_toolspecific(c, t);
    }
    transitions_.emplace(t.id, net.transitions.size());
    net.transitions.push_back(std::move(t));
  }

  void transition_toolspecific(const XmlElement& ts, Transition& t) {
    for (const auto& c : ts.children) {
      if (c.name == "permissive") {
        t.permissive.push_back(GateRef{trim(c.text), where(c)});
      } else if (c.name == "inhibitive") {
        t.inhibitive.push_back(GateRef{trim(c.text), where(c)});
      } else if (c.name == "controller") {
        t.controller = trim(c.text);
      } else if (c.name == "priority") {
        const std::string v = trim(c.text);
        int value = 0;
        auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), value);
        if (ec != std::errc{} || ptr != v.data() + v.size() || v.empty()) {
          error(c, "<priority> must be a whole number, not '" + v + "'");
        } else {
          t.priority = value;
        }
      } else {
        error(c, "unknown element <" + c.name + "> in the cellnet data of transition '" + t.id + "'");
      }
    }
  }

  void arc(const XmlElement& e) {
    auto id = node_id(e);
    if (!id) return;
    const std::string* source = e.attribute("source");
    const std::string* target = e.attribute("target");
    if (source == nullptr || target == nullptr) {
      error(e, "arc '" + *id + "' needs a source and a target");
      return;
    }
    std::uint32_t weight = 1;
    if (const XmlElement* ins = e.child("inscription")) {
      if (auto text = label_text(ins)) {
        auto w = count(*ins, *text, "arc weight", false);
        if (!w) return;
        weight = *w;
      }
    }
    if (e.child("hlinscription") != nullptr) {
      error(e, "arc '" + *id + "' has a high-level inscription: coloured nets are not supported");
      return;
    }
    arcs_.push_back(PendingArc{&e, *source, *target, weight});
  }

  /// Follows reference nodes to the place or transition they stand for.
  std::string dereference(const std::string& id) {
    std::string cur = id;
    for (int hops = 0; hops < 64; ++hops) {
      auto it = references_.find(cur);
      if (it == references_.end()) return cur;
      cur = it->second.first;
    }
    return cur;
  }

  static void add_arc(std::vector<Arc>& arcs, const std::string& place, std::uint32_t weight, base::SourceLocation at) {
    for (auto& a : arcs) {
      if (a.place == place) {
        // Parallel arcs add up; keep the sum below UNBOUNDED.
        const std::uint64_t sum = std::uint64_t{a.weight} + weight;
        a.weight = sum >= UNBOUNDED ? UNBOUNDED - 1 : static_cast<std::uint32_t>(sum);
        return;
      }
    }
    arcs.push_back(Arc{place, weight, std::move(at)});
  }

  void resolve_arcs(Net& net) {
    for (const auto& a : arcs_) {
      const std::string src = dereference(a.source);
      const std::string dst = dereference(a.target);
      const bool src_place = places_.count(src) > 0;
      const bool src_transition = transitions_.count(src) > 0;
      const bool dst_place = places_.count(dst) > 0;
      const bool dst_transition = transitions_.count(dst) > 0;
      const std::string arc_id = *a.element->attribute("id");
      if (!src_place && !src_transition) {
        error(*a.element, "arc '" + arc_id + "' starts at '" + a.source + "', which is no place or transition");
        continue;
      }
      if (!dst_place && !dst_transition) {
        error(*a.element, "arc '" + arc_id + "' ends at '" + a.target + "', which is no place or transition");
        continue;
      }
      if (src_place == dst_place) {
        error(*a.element, "arc '" + arc_id + "' joins two " + (src_place ? "places" : "transitions") +
                              "; an arc goes from a place to a transition or back");
        continue;
      }
      if (src_place) {
        add_arc(net.transitions[transitions_.at(dst)].inputs, src, a.weight, where(*a.element));
      } else {
        add_arc(net.transitions[transitions_.at(src)].outputs, dst, a.weight, where(*a.element));
      }
    }
    // A side loop with equal weights tests the place and leaves it as it was: a read arc.
    for (auto& t : net.transitions) {
      std::vector<Arc> inputs;
      for (auto& in : t.inputs) {
        auto out = std::find_if(t.outputs.begin(), t.outputs.end(),
                                [&](const Arc& o) { return o.place == in.place && o.weight == in.weight; });
        if (out != t.outputs.end()) {
          t.reads.push_back(in);
          t.outputs.erase(out);
        } else {
          inputs.push_back(std::move(in));
        }
      }
      t.inputs = std::move(inputs);
    }
  }

  void net_toolspecific(const XmlElement& ts, Net& net) {
    if (!is_cellnet_tool(ts)) return;
    for (const auto& c : ts.children) {
      if (c.name == "semantics") {
        if (auto s = parse_semantics(trim(c.text))) {
          net.semantics = *s;
          net.semantics_given = true;
        } else {
          error(c, "unknown semantics '" + trim(c.text) + "' (expected ce or pt)");
        }
      } else if (c.name == "arbitration") {
        if (const std::string* p = c.attribute("policy")) {
          if (auto pol = parse_policy(*p)) {
            net.policy = *pol;
          } else {
            error(c, "unknown arbitration policy '" + *p + "'");
          }
        }
        if (const std::string* s = c.attribute("seed")) {
          std::uint64_t seed = 0;
          auto [ptr, ec] = std::from_chars(s->data(), s->data() + s->size(), seed);
          if (ec != std::errc{} || ptr != s->data() + s->size()) {
            error(c, "arbitration seed must be a whole number, not '" + *s + "'");
          } else {
            net.seed = seed;
          }
        }
      } else if (c.name == "interface") {
        Interface iface;
        iface.where = where(c);
        for (const auto& e : c.children) {
          if (e.name == "entry") {
            iface.entry.push_back(trim(e.text));
          } else if (e.name == "exit") {
            iface.exit.push_back(trim(e.text));
          } else {
            error(e, "unknown element <" + e.name + "> in <interface>");
          }
        }
        net.interface = std::move(iface);
      } else {
        error(c, "unknown element <" + c.name + "> in the cellnet data of the net");
      }
    }
  }

  std::string file_;
  base::Diagnostics& diag_;
  // Looked up once per arc end and per node: hashed, since a large model has tens of thousands of each.
  std::unordered_map<std::string, int> node_line_;
  std::unordered_map<std::string, std::size_t> places_;
  std::unordered_map<std::string, std::size_t> transitions_;
  std::unordered_map<std::string, std::pair<std::string, int>> references_;
  std::vector<PendingArc> arcs_;
};

}  // namespace

LoadResult parse_pnml(std::string_view text, const std::string& file) {
  LoadResult result;
  if (text.size() > MAX_PNML_BYTES) {
    result.diagnostics.error(base::SourceLocation{file, 0, 0}, "PNML file is larger than 64 MiB");
    return result;
  }
  detail::XmlParseResult xml = detail::parse_xml(text);
  if (!xml.root) {
    result.diagnostics.error(base::SourceLocation{file, xml.error_line, xml.error_column}, "XML: " + xml.error);
    return result;
  }
  result.net = PnmlParser(file, result.diagnostics).parse(*xml.root);
  if (!result.diagnostics.ok()) result.net.reset();
  return result;
}

LoadResult read_pnml_file(const std::string& path) {
  return base::parse_text_file<LoadResult>(path, "PNML file", parse_pnml);
}

}  // namespace cellnet::net
