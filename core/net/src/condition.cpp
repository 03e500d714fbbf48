// SPDX-License-Identifier: Apache-2.0
// The condition language of `properties:`: a recursive-descent parser over a small tokenizer, and name binding.
#include "cellnet/net/condition.hpp"

#include <charconv>
#include <cstring>
#include <map>

#include "cellnet/base/suggest.hpp"
#include "cellnet/net/compiled_net.hpp"

namespace cellnet::net {
namespace {

/// Characters that end a name: blanks and the operators.
bool name_char(char c) {
  return std::strchr(" \t\r\n()+,<>=!&|", c) == nullptr;
}

/// `[-]DIGITS[.DIGITS]`: a number (a fraction only counts in a derived signal's comparison).
bool is_number(std::string_view word) {
  if (!word.empty() && word.front() == '-') word.remove_prefix(1);
  const std::size_t dot = word.find('.');
  const std::string_view whole = word.substr(0, dot);
  const bool digits = !whole.empty() && whole.find_first_not_of("0123456789") == std::string_view::npos;
  if (dot == std::string_view::npos) return digits;
  const std::string_view fraction = word.substr(dot + 1);
  return digits && !fraction.empty() && fraction.find_first_not_of("0123456789") == std::string_view::npos;
}

struct Token {
  enum class Kind { NAME, NUMBER, LPAREN, RPAREN, COMMA, PLUS, COMPARE, AND, OR, NOT, END, BAD };
  Kind kind = Kind::END;
  std::string_view text;
  std::size_t offset = 0;
  Condition::Compare compare = Condition::Compare::GE;
};

class Parser {
 public:
  Parser(std::string_view text, const base::SourceLocation& at, base::Diagnostics& diag)
      : text_(text), at_(at), diag_(diag) {
    advance();
  }

  std::optional<Condition> parse() {
    if (token_.kind == Token::Kind::END) {
      error(token_, "the condition is empty");
      return std::nullopt;
    }
    auto c = parse_or(0);
    if (!c) return std::nullopt;
    if (token_.kind != Token::Kind::END) {
      error(token_, "unexpected '" + std::string(token_.text) + "' after the condition (expected `and`, `or` or " +
                        "the end)");
      return std::nullopt;
    }
    return c;
  }

 private:
  /// Where offset `i` of the text was written: the line's column for the first line, a best guess after a line
  /// break (YAML strips a block's indentation).
  base::SourceLocation where(std::size_t i) const {
    base::SourceLocation w = at_;
    std::size_t line_start = 0;
    int lines = 0;
    for (std::size_t k = 0; k < i && k < text_.size(); ++k) {
      if (text_[k] == '\n') {
        ++lines;
        line_start = k + 1;
      }
    }
    if (lines == 0) {
      w.column = at_.column + static_cast<int>(i);
    } else {
      w.line = at_.line + lines;
      w.column = static_cast<int>(i - line_start) + 1;
    }
    return w;
  }

  void error(const Token& t, const std::string& message) {
    if (!failed_) diag_.error(where(t.offset), message);
    failed_ = true;
  }

  void advance() {
    std::size_t i = pos_;
    while (i < text_.size() && std::strchr(" \t\r\n", text_[i]) != nullptr) ++i;
    token_ = Token{};
    token_.offset = i;
    if (i >= text_.size()) {
      token_.kind = Token::Kind::END;
      token_.text = "end of the condition";
      pos_ = i;
      return;
    }
    auto two = [&](const char* s) { return text_.substr(i, 2) == s; };
    auto take = [&](Token::Kind k, std::size_t n) {
      token_.kind = k;
      token_.text = text_.substr(i, n);
      pos_ = i + n;
    };
    auto compare = [&](Condition::Compare c, std::size_t n) {
      token_.compare = c;
      take(Token::Kind::COMPARE, n);
    };
    const char c = text_[i];
    if (c == '(') return take(Token::Kind::LPAREN, 1);
    if (c == ')') return take(Token::Kind::RPAREN, 1);
    if (c == ',') return take(Token::Kind::COMMA, 1);
    if (c == '+') return take(Token::Kind::PLUS, 1);
    if (two("<=")) return compare(Condition::Compare::LE, 2);
    if (two(">=")) return compare(Condition::Compare::GE, 2);
    if (two("==")) return compare(Condition::Compare::EQ, 2);
    if (two("!=")) return compare(Condition::Compare::NE, 2);
    if (c == '<') return compare(Condition::Compare::LT, 1);
    if (c == '>') return compare(Condition::Compare::GT, 1);
    if (c == '=') return compare(Condition::Compare::EQ, 1);
    if (c == '!') return take(Token::Kind::NOT, 1);
    if (two("&&")) return take(Token::Kind::AND, 2);
    if (two("||")) return take(Token::Kind::OR, 2);
    if (c == '&' || c == '|') return take(Token::Kind::BAD, 1);
    std::size_t j = i;
    while (j < text_.size() && name_char(text_[j])) ++j;
    const std::string_view word = text_.substr(i, j - i);
    Token::Kind kind = Token::Kind::NAME;
    if (word == "and") kind = Token::Kind::AND;
    if (word == "or") kind = Token::Kind::OR;
    if (word == "not") kind = Token::Kind::NOT;
    if (is_number(word)) kind = Token::Kind::NUMBER;
    take(kind, j - i);
  }

  bool deeper(int depth) {
    if (depth < MAX_CONDITION_DEPTH) return true;
    error(token_, "the condition is nested too deeply");
    return false;
  }

  std::optional<Condition> parse_or(int depth) {
    return parse_list(depth, Token::Kind::OR, Condition::Op::OR, [this](int d) { return parse_and(d); });
  }

  std::optional<Condition> parse_and(int depth) {
    return parse_list(depth, Token::Kind::AND, Condition::Op::AND, [this](int d) { return parse_unary(d); });
  }

  /// `item (sep item)*`, one operand when there is no separator.
  template <typename Item>
  std::optional<Condition> parse_list(int depth, Token::Kind sep, Condition::Op op, Item item) {
    if (!deeper(depth)) return std::nullopt;
    const std::size_t start = token_.offset;
    auto first = item(depth + 1);
    if (!first) return std::nullopt;
    if (token_.kind != sep) return first;
    Condition list;
    list.op = op;
    list.where = where(start);
    list.operands.push_back(std::move(*first));
    while (token_.kind == sep) {
      advance();
      auto next = item(depth + 1);
      if (!next) return std::nullopt;
      list.operands.push_back(std::move(*next));
    }
    return list;
  }

  std::optional<Condition> parse_unary(int depth) {
    if (!deeper(depth)) return std::nullopt;
    if (token_.kind == Token::Kind::NOT) {
      Condition c;
      c.op = Condition::Op::NOT;
      c.where = where(token_.offset);
      advance();
      auto operand = parse_unary(depth + 1);
      if (!operand) return std::nullopt;
      c.operands.push_back(std::move(*operand));
      return c;
    }
    return parse_primary(depth + 1);
  }

  std::optional<Condition> parse_primary(int depth) {
    Condition c;
    c.where = where(token_.offset);
    if (token_.kind == Token::Kind::LPAREN) {
      advance();
      auto inner = parse_or(depth + 1);
      if (!inner) return std::nullopt;
      if (!expect(Token::Kind::RPAREN, "`)`")) return std::nullopt;
      return inner;
    }
    if (token_.kind == Token::Kind::NAME && (token_.text == "true" || token_.text == "false")) {
      c.op = token_.text == "true" ? Condition::Op::TRUE : Condition::Op::FALSE;
      advance();
      return c;
    }
    if (token_.kind == Token::Kind::NAME && token_.text == "enabled" && peek_is('(')) {
      c.op = Condition::Op::ENABLED;
      advance();
      advance();  // the `(`
      while (true) {
        if (token_.kind != Token::Kind::NAME) {
          error(token_, "expected a transition id in enabled(...), found '" + std::string(token_.text) + "'");
          return std::nullopt;
        }
        c.transitions.push_back(NameRef{std::string(token_.text), where(token_.offset), 0});
        advance();
        if (token_.kind != Token::Kind::COMMA) break;
        advance();
      }
      if (!expect(Token::Kind::RPAREN, "`,` or `)`")) return std::nullopt;
      return c;
    }
    const Token first = token_;
    auto left = parse_sum();
    if (!left) return std::nullopt;
    c.op = Condition::Op::COMPARE;
    c.left = std::move(*left);
    if (token_.kind != Token::Kind::COMPARE) {
      // A bare place (or sum of places) means "marked": at least one token.
      if (c.left.places.empty()) {
        error(first, "a number alone is no condition (compare it: `P >= " + std::string(first.text) + "`)");
        return std::nullopt;
      }
      c.compare = Condition::Compare::GE;
      c.right.constant = 1;
      c.right.real = 1;
      c.bare = true;
      return c;
    }
    c.compare = token_.compare;
    advance();
    auto right = parse_sum();
    if (!right) return std::nullopt;
    c.right = std::move(*right);
    if (token_.kind == Token::Kind::COMPARE) {
      error(token_, "comparisons do not chain: join them with `and`");
      return std::nullopt;
    }
    return c;
  }

  std::optional<TokenSum> parse_sum() {
    TokenSum sum;
    while (true) {
      if (token_.kind == Token::Kind::NUMBER) {
        if (!add_number(sum)) return std::nullopt;
      } else if (token_.kind == Token::Kind::NAME) {
        sum.places.push_back(NameRef{std::string(token_.text), where(token_.offset), 0});
      } else {
        error(token_, "expected a place id, a number, `(`, `not`, `enabled(T)`, `true` or `false`, found '" +
                          std::string(token_.text) + "'");
        return std::nullopt;
      }
      advance();
      if (token_.kind != Token::Kind::PLUS) return sum;
      advance();
    }
  }

  /// Adds the current NUMBER token to `sum`: whole numbers exactly (token counts), every number as a real too.
  bool add_number(TokenSum& sum) {
    const auto* first = token_.text.data();
    const auto* last = first + token_.text.size();
    double real = 0;
    if (const auto [ptr, ec] = std::from_chars(first, last, real); ec != std::errc{} || ptr != last) {
      error(token_, "the number '" + std::string(token_.text) + "' is too large");
      return false;
    }
    sum.real += real;
    if (token_.text.find('.') != std::string_view::npos) {
      sum.whole = false;
      return true;
    }
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc{} || ptr != last || v > (INT64_MAX >> 2) - sum.constant || v < -(INT64_MAX >> 2)) {
      error(token_, "the number '" + std::string(token_.text) + "' is too large");
      return false;
    }
    sum.constant += v;
    return true;
  }

  bool expect(Token::Kind kind, const char* what) {
    if (token_.kind == kind) {
      advance();
      return true;
    }
    error(token_, std::string("expected ") + what + ", found '" + std::string(token_.text) + "'");
    return false;
  }

  /// Whether the next non-blank character after the current token is `c`.
  bool peek_is(char c) const {
    std::size_t i = pos_;
    while (i < text_.size() && std::strchr(" \t\r\n", text_[i]) != nullptr) ++i;
    return i < text_.size() && text_[i] == c;
  }

  std::string_view text_;
  base::SourceLocation at_;
  base::Diagnostics& diag_;
  std::size_t pos_ = 0;
  Token token_;
  bool failed_ = false;
};

class Binder {
 public:
  Binder(const CompiledNet& net, const std::string& property, base::Diagnostics& diag)
      : net_(net), property_(property), diag_(diag) {}

  bool bind(Condition& c) {
    for (auto& o : c.operands) bind(o);
    for (auto* sum : {&c.left, &c.right}) {
      for (auto& p : sum->places) bind_place(p);
      if (!sum->whole) fail(c.where, "property '" + property_ + "': token counts are whole numbers, not fractions");
    }
    for (auto& t : c.transitions) bind_transition(t);
    return ok_;
  }

  bool bind(TokenSum& sum) {
    for (auto& p : sum.places) bind_place(p);
    return ok_;
  }

 private:
  std::int64_t find(const std::string& name, bool place) const {
    return place ? net_.find_place(name) : net_.find_transition(name);
  }

  void bind_place(NameRef& p) {
    if (const auto i = find(p.name, true); i >= 0) {
      p.id = static_cast<std::uint32_t>(i);
      return;
    }
    std::string hint = base::did_you_mean(p.name, net_.place_ids);
    if (hint.empty() && find(p.name, false) >= 0) {
      hint = " ('" + p.name + "' is a transition: write enabled(" + p.name + ") for \"it can fire\")";
    }
    fail(p.where, "property '" + property_ + "': no place '" + p.name + "'" + hint);
  }

  void bind_transition(NameRef& t) {
    if (const auto i = find(t.name, false); i >= 0) {
      t.id = static_cast<std::uint32_t>(i);
      return;
    }
    std::string hint = base::did_you_mean(t.name, net_.transition_ids);
    if (hint.empty() && find(t.name, true) >= 0) hint = " ('" + t.name + "' is a place: write it without enabled())";
    fail(t.where, "property '" + property_ + "': no transition '" + t.name + "'" + hint);
  }

  void fail(const base::SourceLocation& where, std::string message) {
    diag_.error(where, std::move(message));
    ok_ = false;
  }

  const CompiledNet& net_;
  const std::string& property_;
  base::Diagnostics& diag_;
  bool ok_ = true;
};

}  // namespace

std::optional<Condition> parse_condition(std::string_view text, const base::SourceLocation& at,
                                         base::Diagnostics& diagnostics) {
  return Parser(text, at, diagnostics).parse();
}

bool bind_condition(Condition& condition, const CompiledNet& net, const std::string& property,
                    base::Diagnostics& diagnostics) {
  return Binder(net, property, diagnostics).bind(condition);
}

bool bind_token_sum(TokenSum& sum, const CompiledNet& net, const std::string& property,
                    base::Diagnostics& diagnostics) {
  return Binder(net, property, diagnostics).bind(sum);
}

std::vector<Property> bind_properties(const Net& net, const CompiledNet& compiled, base::Diagnostics& diagnostics) {
  std::vector<Property> out;
  std::map<std::string, const PropertyDecl*> seen;
  for (const auto& decl : net.properties) {
    if (auto [it, fresh] = seen.emplace(decl.name, &decl); !fresh) {
      diagnostics.error(decl.where, "duplicate property '" + decl.name + "' (first declared at line " +
                                        std::to_string(it->second->where.line) + ")");
      continue;
    }
    if (decl.name.empty()) {
      diagnostics.error(decl.where, "a property's name is empty");
      continue;
    }
    auto condition = parse_condition(decl.condition, decl.text_at, diagnostics);
    if (!condition || !bind_condition(*condition, compiled, decl.name, diagnostics)) continue;
    out.push_back(Property{decl.name, decl.kind, std::move(*condition), decl.where});
  }
  return out;
}

bool uses_enabling(const Condition& condition) {
  if (condition.op == Condition::Op::ENABLED) return true;
  for (const auto& o : condition.operands) {
    if (uses_enabling(o)) return true;
  }
  return false;
}

}  // namespace cellnet::net
