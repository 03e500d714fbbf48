// SPDX-License-Identifier: Apache-2.0
// Derived signals: what their expressions may read, binding them into the compiled net, evaluating them.
#include "cellnet/net/derived_signal.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <optional>
#include <set>
#include <unordered_map>

#include "cellnet/base/suggest.hpp"
#include "cellnet/net/gate.hpp"

namespace cellnet::net {
namespace {

/// A sample carries at most 64 values (ipc::max_sample_values).
constexpr std::uint32_t MAX_SAMPLE_INDEX = 63;

/// A compared name split: `hand.slip[1]` is value 1 of sample `hand.slip`; nullopt when it is no
/// DEVICE.SAMPLE[K].
std::optional<SampleInput> parse_sample(const std::string& text) {
  SampleInput sample{text, 0};
  if (const auto open = text.find('['); open != std::string::npos) {
    if (text.back() != ']' || open + 2 >= text.size()) return std::nullopt;
    const char* first = text.data() + open + 1;
    const char* last = text.data() + text.size() - 1;
    const auto [ptr, ec] = std::from_chars(first, last, sample.index);
    if (ec != std::errc{} || ptr != last || sample.index > MAX_SAMPLE_INDEX) return std::nullopt;
    sample.name = text.substr(0, open);
  }
  if (!is_signal_name(sample.name) || sample.name.find('.') == std::string::npos) return std::nullopt;
  return sample;
}

/// Calls `bare` for every name an expression reads as a signal's truth, `compared` for every name compared with
/// a number (a sample value), `enabled` for every `enabled(...)`.
template <class Bare, class Compared, class Enabled>
void each_name(Condition& c, const Bare& bare, const Compared& compared, const Enabled& enabled) {
  for (auto& o : c.operands) each_name(o, bare, compared, enabled);
  if (c.op == Condition::Op::ENABLED) enabled(c);
  if (c.op != Condition::Op::COMPARE) return;
  for (auto* sum : {&c.left, &c.right}) {
    for (auto& name : sum->places) {
      if (c.bare) {
        bare(name);
      } else {
        compared(name);
      }
    }
  }
}

/// The expression of a derived signal whose text parsed when the file was read.
Condition parsed_expression(const DerivedSignalDecl& d) {
  base::Diagnostics ignored;  // reported when the file was read; a net with a bad expression never gets here
  auto expression = parse_condition(d.expression, d.text_at, ignored);
  assert(expression && "the reader keeps only derived signals whose expression parsed");
  return expression ? std::move(*expression) : Condition{};
}

class DerivedValidator {
 public:
  DerivedValidator(const Net& net, base::Diagnostics& diag) : net_(net), diag_(diag) {
    for (const auto& p : net.places) {
      if (p.action) action_places_.push_back(p.id);
    }
  }

  void run() {
    std::map<std::string, const DerivedSignalDecl*> seen;
    for (const auto& d : net_.derived) {
      if (!is_signal_name(d.name)) {
        diag_.error(d.where, "derived signal name '" + d.name +
                                 "' must be a signal name (letters, digits and '_', joined by '.', '/' or '-')");
      } else if (auto [it, fresh] = seen.emplace(d.name, &d); !fresh) {
        diag_.error(d.where, "duplicate derived signal '" + d.name + "' (first declared at line " +
                                 std::to_string(it->second->where.line) + ")");
      }
      check(d);
      declared_.insert(d.name);
    }
  }

 private:
  void check(const DerivedSignalDecl& d) {
    Condition expression = parsed_expression(d);
    const std::string what = "derived signal '" + d.name + "': ";
    each_name(
        expression, [&](const NameRef& n) { check_signal(d, n, what); },
        [&](const NameRef& n) {
          if (parse_sample(n.name)) return;
          diag_.error(n.where, what + "'" + n.name +
                                   "' is in a comparison, so it must be a sample value DEVICE.SAMPLE or "
                                   "DEVICE.SAMPLE[K] (K from 0 to 63); a signal is read alone, or with `not`");
        },
        [&](const Condition& c) {
          diag_.error(c.where, what + "enabled(...) asks about the marking; a derived signal reads signals and "
                                      "sample values");
        });
  }

  void check_signal(const DerivedSignalDecl& d, const NameRef& n, const std::string& what) {
    const auto gate = parse_gate(n.name);
    if (!gate) {
      diag_.error(n.where, what + "'" + n.name + "' is not a signal name");
      return;
    }
    if (gate->kind == GateKind::PLACE) {
      diag_.error(n.where, what + "reads signals and sample values, not places ('" + n.name +
                               "'): gate the transition with it instead");
      return;
    }
    if (gate->kind != GateKind::SIGNAL) {
      if (std::find(action_places_.begin(), action_places_.end(), gate->name) == action_places_.end()) {
        diag_.error(n.where, what + "no action place '" + gate->name + "' for '" + n.name + "'" +
                                 base::did_you_mean(gate->name, action_places_));
      }
      return;
    }
    if (gate->name == d.name) {
      diag_.error(n.where, what + "reads itself");
      return;
    }
    const bool derived = std::any_of(net_.derived.begin(), net_.derived.end(),
                                     [&](const DerivedSignalDecl& o) { return o.name == gate->name; });
    if (derived && declared_.count(gate->name) == 0) {
      diag_.error(n.where, what + "reads derived signal '" + gate->name +
                               "', declared after it: a derived signal reads only those declared before it");
    }
  }

  const Net& net_;
  base::Diagnostics& diag_;
  std::vector<std::string> action_places_;
  std::set<std::string> declared_;
};

SignalId add_signal(CompiledNet& c, const std::string& name) {
  auto [it, fresh] = c.signal_index.emplace(name, static_cast<SignalId>(c.signals.size()));
  if (fresh) c.signals.push_back(SignalInfo{name, GateKind::SIGNAL, 0});
  return it->second;
}

std::uint32_t add_sample(CompiledNet& c, const SampleInput& sample) {
  auto& entries = c.sample_index[sample.name];
  for (const std::uint32_t e : entries) {
    if (c.samples[e].index == sample.index) return e;
  }
  entries.push_back(static_cast<std::uint32_t>(c.samples.size()));
  c.samples.push_back(sample);
  return entries.back();
}

template <class List, class Value>
void add_once(List& list, Value v) {
  if (std::find(list.begin(), list.end(), v) == list.end()) list.push_back(v);
}

}  // namespace

void validate_derived(const Net& net, base::Diagnostics& diagnostics) { DerivedValidator(net, diagnostics).run(); }

void compile_derived(const Net& net, CompiledNet& c) {
  // Every derived signal's own signal first, so an input can be told to be one; an input that is the derived
  // signal itself or a later one (which validate_derived refuses) is read but never re-evaluates it, so no
  // input net can make evaluation go round in a circle.
  std::unordered_map<SignalId, std::size_t> order;
  for (std::size_t i = 0; i < net.derived.size(); ++i) order.emplace(add_signal(c, net.derived[i].name), i);
  for (std::size_t i = 0; i < net.derived.size(); ++i) {
    const auto& d = net.derived[i];
    DerivedSignal out{d.name, add_signal(c, d.name), d.expression, parsed_expression(d), {}, {}, d.where};
    each_name(
        out.expression,
        [&](NameRef& n) {
          n.id = add_signal(c, n.name);  // a status signal (`done:P`) is in already, a plain one may not be
          const auto earlier = order.find(n.id);
          if (earlier == order.end() || earlier->second < i) add_once(out.signal_inputs, n.id);
        },
        [&](NameRef& n) {
          const auto sample = parse_sample(n.name);
          n.id = add_sample(c, sample ? *sample : SampleInput{n.name, 0});
          add_once(out.sample_inputs, n.id);
        },
        [](const Condition&) {});
    c.derived.push_back(std::move(out));
  }
  c.derived_of.assign(c.signals.size(), -1);
  c.signal_readers.assign(c.signals.size(), {});
  c.sample_readers.assign(c.samples.size(), {});
  for (std::uint32_t i = 0; i < c.derived.size(); ++i) {
    const DerivedSignal& d = c.derived[i];
    c.derived_of[d.signal] = static_cast<std::int32_t>(i);
    for (const SignalId s : d.signal_inputs) c.signal_readers[s].push_back(i);
    for (const std::uint32_t s : d.sample_inputs) c.sample_readers[s].push_back(i);
  }
}

bool evaluate_derived(const Condition& c, std::span<const std::uint8_t> signals,
                      std::span<const double> samples) noexcept {
  switch (c.op) {
    case Condition::Op::TRUE:
      return true;
    case Condition::Op::FALSE:
    case Condition::Op::ENABLED:
      return false;
    case Condition::Op::NOT:
      return !evaluate_derived(c.operands.front(), signals, samples);
    case Condition::Op::AND:
      return std::all_of(c.operands.begin(), c.operands.end(),
                         [&](const Condition& o) { return evaluate_derived(o, signals, samples); });
    case Condition::Op::OR:
      return std::any_of(c.operands.begin(), c.operands.end(),
                         [&](const Condition& o) { return evaluate_derived(o, signals, samples); });
    case Condition::Op::COMPARE:
      break;
  }
  auto value = [&](const TokenSum& sum) {
    double v = sum.real;
    for (const auto& n : sum.places) v += c.bare ? static_cast<double>(signals[n.id] != 0) : samples[n.id];
    return v;
  };
  return compare(c.compare, value(c.left), value(c.right));
}

std::map<std::string, bool> fix_derived(const CompiledNet& net, const std::map<std::string, bool>& fixed) {
  std::map<std::string, bool> out = fixed;
  std::vector<std::uint8_t> values(net.signals.size(), 0);
  std::vector<double> no_samples(net.samples.size(), 0.0);
  for (const DerivedSignal& d : net.derived) {
    if (out.count(d.name) != 0 || !d.sample_inputs.empty()) continue;
    bool all_fixed = true;
    for (const SignalId s : d.signal_inputs) {
      const auto it = out.find(net.signals[s].name);
      all_fixed = all_fixed && it != out.end();
      if (it != out.end()) values[s] = it->second ? 1 : 0;
    }
    if (all_fixed) out[d.name] = evaluate_derived(d.expression, values, no_samples);
  }
  return out;
}

}  // namespace cellnet::net
