// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file Conditions over a marking and over which transitions it enables: the language of the net file's
/// `properties:` section (issue 18, nets/README.md "Properties"). Parsed into a tree, bound to a compiled net's
/// place and transition numbers, evaluated per marking. The tree is the contest's atoms too (a token sum compared
/// with another, "one of these transitions is enabled"), so its formulas can be built on it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cellnet/base/diagnostic.hpp"
#include "cellnet/net/net.hpp"

namespace cellnet::net {

// compiled_net.hpp includes this header (a derived signal's expression is a Condition), so it is only named here.
struct CompiledNet;
using TransitionId = std::uint32_t;

/// A name written in a condition, with where it was written and, once bound, its number.
struct NameRef {
  std::string name;
  base::SourceLocation where;
  std::uint32_t id = 0;
};

/// A sum of token counts and a constant: `a + b + 2`. In a derived signal's expression the names are sample
/// values and the constant may have a fraction (`hand.slip[1] > 2.5`): `real` holds it, `whole` says it has none.
struct TokenSum {
  std::vector<NameRef> places;
  std::int64_t constant = 0;
  double real = 0;
  bool whole = true;
};

/// A condition as a tree. NOT has one operand, AND and OR two or more; COMPARE compares two sums; ENABLED holds
/// when any of its transitions is enabled.
struct Condition {
  enum class Op { TRUE, FALSE, NOT, AND, OR, COMPARE, ENABLED };
  enum class Compare { LT, LE, EQ, NE, GE, GT };
  Op op = Op::TRUE;
  std::vector<Condition> operands;
  Compare compare = Compare::GE;
  TokenSum left;
  TokenSum right;
  std::vector<NameRef> transitions;
  bool bare = false;  ///< a COMPARE written as a name alone (`P`, meaning `P >= 1`): a signal's truth in a derived one
  base::SourceLocation where;
};

/// Parser recursion deeper than this is refused, so any input keeps the stack bounded (about 100 levels of
/// parentheses).
inline constexpr int MAX_CONDITION_DEPTH = 400;

/// Parses a condition's text; `at` is where its first character was written. Problems (with FILE:LINE:COL) go
/// to `diagnostics`; nullopt when there was one.
std::optional<Condition> parse_condition(std::string_view text, const base::SourceLocation& at,
                                         base::Diagnostics& diagnostics);

/// Resolves the names of a parsed condition to `net`'s places and transitions (macro-qualified after expansion:
/// `to_station/subgoal`). Unknown names are reported, naming `property`, with a did-you-mean; false when one was.
bool bind_condition(Condition& condition, const CompiledNet& net, const std::string& property,
                    base::Diagnostics& diagnostics);

/// Resolves the place names of a sum like bind_condition does.
bool bind_token_sum(TokenSum& sum, const CompiledNet& net, const std::string& property,
                    base::Diagnostics& diagnostics);

/// Whether `a` compares to `b` as `op` says (token counts, or a derived signal's sample values).
template <typename Value>
bool compare(Condition::Compare op, Value a, Value b) {
  switch (op) {
    case Condition::Compare::LT: return a < b;
    case Condition::Compare::LE: return a <= b;
    case Condition::Compare::EQ: return a == b;
    case Condition::Compare::NE: return a != b;
    case Condition::Compare::GE: return a >= b;
    case Condition::Compare::GT: return a > b;
  }
  return false;
}

/// The value of a sum in a marking (token counts indexed by place number).
inline std::int64_t evaluate(const TokenSum& sum, const std::uint32_t* marking) {
  std::int64_t v = sum.constant;
  for (const auto& p : sum.places) v += marking[p.id];
  return v;
}

/// Whether a bound condition holds in a marking; `enabled(t)` tells whether transition t is enabled there.
template <typename Enabled>
bool evaluate(const Condition& c, const std::uint32_t* marking, const Enabled& enabled) {
  switch (c.op) {
    case Condition::Op::TRUE:
      return true;
    case Condition::Op::FALSE:
      return false;
    case Condition::Op::NOT:
      return !evaluate(c.operands.front(), marking, enabled);
    case Condition::Op::AND:
      for (const auto& o : c.operands) {
        if (!evaluate(o, marking, enabled)) return false;
      }
      return true;
    case Condition::Op::OR:
      for (const auto& o : c.operands) {
        if (evaluate(o, marking, enabled)) return true;
      }
      return false;
    case Condition::Op::ENABLED:
      for (const auto& t : c.transitions) {
        if (enabled(static_cast<TransitionId>(t.id))) return true;
      }
      return false;
    case Condition::Op::COMPARE:
      return compare(c.compare, evaluate(c.left, marking), evaluate(c.right, marking));
  }
  return false;
}

/// A property of a net file with its condition parsed and bound to a compiled net.
struct Property {
  std::string name;
  PropertyKind kind = PropertyKind::NEVER;
  Condition condition;
  base::SourceLocation where;
};

/// Parses and binds every property of `net` (expanded) against its compiled form; duplicate names and every
/// other problem go to `diagnostics`, and only the properties without one are returned.
std::vector<Property> bind_properties(const Net& net, const CompiledNet& compiled, base::Diagnostics& diagnostics);

/// Whether a condition asks which transitions are enabled (then evaluating it needs the enabled set).
bool uses_enabling(const Condition& condition);

}  // namespace cellnet::net
