// SPDX-License-Identifier: Apache-2.0
// Reads the contest's formula files: a <property-set> of <property> elements, each an id and a <formula> that is
// `all-paths/globally φ`, `exists-path/finally φ` or `place-bound`. φ is built on net/condition.hpp's tree, so the
// analysis evaluates a contest formula exactly like a property of a net file.
#include "cellnet/net/io/mcc_formula_reader.hpp"

#include <charconv>
#include <map>
#include <optional>

#include "cellnet/base/text_file.hpp"
#include "io/xml_reader.hpp"

namespace cellnet::net {
namespace {

using detail::XmlElement;

constexpr std::size_t MAX_FORMULA_BYTES = 64U * 1024U * 1024U;

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

/// The contest's integer comparisons (2025 writes only integer-le; the others are in its grammar).
const std::map<std::string, Condition::Compare>& comparisons() {
  static const std::map<std::string, Condition::Compare> table = {
      {"integer-le", Condition::Compare::LE}, {"integer-lt", Condition::Compare::LT},
      {"integer-ge", Condition::Compare::GE}, {"integer-gt", Condition::Compare::GT},
      {"integer-eq", Condition::Compare::EQ}, {"integer-ne", Condition::Compare::NE}};
  return table;
}

class FormulaParser {
 public:
  FormulaParser(std::string file, base::Diagnostics& diag) : file_(std::move(file)), diag_(diag) {}

  std::vector<ContestFormula> parse(const XmlElement& root) {
    std::vector<ContestFormula> out;
    if (root.name != "property-set") {
      error(root, "the root element is <" + root.name + ">, expected <property-set> (a contest formula file)");
      return out;
    }
    for (const auto& p : root.children) {
      if (p.name != "property") {
        error(p, "<property-set> holds <" + p.name + ">, expected <property>");
        continue;
      }
      if (auto f = property(p)) out.push_back(std::move(*f));
    }
    return out;
  }

 private:
  std::optional<ContestFormula> property(const XmlElement& e) {
    ContestFormula f;
    f.where = where(e);
    const XmlElement* id = e.child("id");
    const XmlElement* formula = e.child("formula");
    if (id == nullptr || trim(id->text).empty()) {
      error(e, "<property> has no <id>");
      return std::nullopt;
    }
    f.id = trim(id->text);
    if (formula == nullptr || formula->children.size() != 1) {
      error(formula == nullptr ? e : *formula, "property '" + f.id + "': expected one <formula> with one element");
      return std::nullopt;
    }
    const XmlElement& top = formula->children.front();
    const bool ok = top.name == "place-bound" ? places(top, f.bound.places) : temporal(top, f);
    if (!ok) return std::nullopt;
    if (top.name == "place-bound") f.kind = ContestFormula::Kind::PLACE_BOUND;
    return f;
  }

  /// `all-paths/globally φ` or `exists-path/finally φ`.
  bool temporal(const XmlElement& e, ContestFormula& f) {
    const bool all = e.name == "all-paths";
    const char* inner = all ? "globally" : "finally";
    if ((!all && e.name != "exists-path") || e.children.size() != 1 || e.children.front().name != inner) {
      error(e, "property '" + f.id + "': expected all-paths/globally, exists-path/finally or place-bound, found <" +
                   e.name + ">" + (e.children.empty() ? "" : " over <" + e.children.front().name + ">"));
      return false;
    }
    const XmlElement& op = e.children.front();
    if (op.children.size() != 1) {
      error(op, "<" + op.name + "> needs one operand, found " + std::to_string(op.children.size()));
      return false;
    }
    f.kind = all ? ContestFormula::Kind::ALL_GLOBALLY : ContestFormula::Kind::EXISTS_FINALLY;
    auto c = state_formula(op.children.front());
    if (!c) return false;
    f.condition = std::move(*c);
    return true;
  }

  /// φ: a Boolean combination of comparisons, fireability and constants over one marking.
  std::optional<Condition> state_formula(const XmlElement& e) {
    Condition c;
    c.where = where(e);
    if (e.name == "true" || e.name == "false") {
      c.op = e.name == "true" ? Condition::Op::TRUE : Condition::Op::FALSE;
      return c;
    }
    if (e.name == "conjunction" || e.name == "disjunction" || e.name == "negation") {
      c.op = e.name == "conjunction" ? Condition::Op::AND
             : e.name == "disjunction" ? Condition::Op::OR
                                       : Condition::Op::NOT;
      const bool unary = c.op == Condition::Op::NOT;
      if (e.children.empty() || (unary && e.children.size() != 1)) {
        error(e, "<" + e.name + "> needs " + (unary ? "one operand" : "operands") + ", found " +
                     std::to_string(e.children.size()));
        return std::nullopt;
      }
      for (const auto& o : e.children) {
        auto operand = state_formula(o);
        if (!operand) return std::nullopt;
        c.operands.push_back(std::move(*operand));
      }
      return c;
    }
    if (e.name == "is-fireable") {
      c.op = Condition::Op::ENABLED;
      if (!names(e, "transition", c.transitions)) return std::nullopt;
      return c;
    }
    if (const auto it = comparisons().find(e.name); it != comparisons().end()) {
      c.op = Condition::Op::COMPARE;
      c.compare = it->second;
      if (e.children.size() != 2) {
        error(e, "<" + e.name + "> compares two integers, found " + std::to_string(e.children.size()) + " operands");
        return std::nullopt;
      }
      if (!integer(e.children[0], c.left) || !integer(e.children[1], c.right)) return std::nullopt;
      return c;
    }
    error(e, "<" + e.name + "> is not part of the reachability fragment (expected conjunction, disjunction, "
                 "negation, integer-le, is-fireable, true or false)");
    return std::nullopt;
  }

  /// `tokens-count` (a sum of places) or `integer-constant`.
  bool integer(const XmlElement& e, TokenSum& sum) {
    if (e.name == "tokens-count") return places(e, sum.places);
    if (e.name == "integer-constant") {
      const std::string text = trim(e.text);
      std::int64_t value = 0;
      const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (text.empty() || ec != std::errc{} || ptr != text.data() + text.size()) {
        error(e, "<integer-constant> '" + text + "' is no integer");
        return false;
      }
      sum.constant = value;
      return true;
    }
    error(e, "<" + e.name + "> is no integer expression (expected tokens-count or integer-constant)");
    return false;
  }

  bool places(const XmlElement& e, std::vector<NameRef>& out) { return names(e, "place", out); }

  /// The `<kind>NAME</kind>` children of e (at least one).
  bool names(const XmlElement& e, const std::string& kind, std::vector<NameRef>& out) {
    for (const auto& c : e.children) {
      if (c.name != kind || trim(c.text).empty()) {
        error(c, "<" + e.name + "> holds <" + c.name + ">, expected <" + kind + "> with a name");
        return false;
      }
      out.push_back(NameRef{trim(c.text), where(c), 0});
    }
    if (out.empty()) {
      error(e, "<" + e.name + "> names no " + kind);
      return false;
    }
    return true;
  }

  base::SourceLocation where(const XmlElement& e) const { return base::SourceLocation{file_, e.line, e.column}; }
  void error(const XmlElement& e, const std::string& message) { diag_.error(where(e), message); }

  std::string file_;
  base::Diagnostics& diag_;
};

}  // namespace

ContestFormulasResult parse_contest_formulas(std::string_view text, const std::string& file) {
  ContestFormulasResult result;
  if (text.size() > MAX_FORMULA_BYTES) {
    result.diagnostics.error(base::SourceLocation{file, 0, 0}, "formula file is larger than 64 MiB");
    return result;
  }
  const detail::XmlParseResult xml = detail::parse_xml(text);
  if (!xml.root) {
    result.diagnostics.error(base::SourceLocation{file, xml.error_line, xml.error_column}, "XML: " + xml.error);
    return result;
  }
  result.formulas = FormulaParser(file, result.diagnostics).parse(*xml.root);
  if (!result.ok()) result.formulas.clear();
  return result;
}

ContestFormulasResult read_contest_formulas_file(const std::string& path) {
  return base::parse_text_file<ContestFormulasResult>(path, "formula file", parse_contest_formulas);
}

bool bind_contest_formulas(std::vector<ContestFormula>& formulas, const CompiledNet& net,
                           base::Diagnostics& diagnostics) {
  bool ok = true;
  for (auto& f : formulas) {
    const bool bound = f.kind == ContestFormula::Kind::PLACE_BOUND
                           ? bind_token_sum(f.bound, net, f.id, diagnostics)
                           : bind_condition(f.condition, net, f.id, diagnostics);
    ok = ok && bound;
  }
  return ok;
}

}  // namespace cellnet::net
