// SPDX-License-Identifier: Apache-2.0
// The sequence-program parser: every bad line becomes a Problem with its column; nothing throws on input.
#include <fstream>
#include <sstream>

#include "cellnet/base/suggest.hpp"
#include "cellnet/robot_language/program.hpp"
#include "line_scanner.hpp"

namespace cellnet::robot {

using detail::Word;

const std::vector<std::string>& keywords() {
  static const std::vector<std::string> words = {"MOVE",    "MOVES", "MOVEC",    "APPRO", "APPROS",  "DEPART",
                                                 "DEPARTS", "OPEN",  "CLOSE",    "GRASP", "RELEASE", "FRAME",
                                                 "SPEED",   "DELAY", "CONTINUE", "STOP"};
  return words;
}

const std::string& keyword(Op op) {
  return keywords().at(static_cast<std::size_t>(op));
}

namespace {

/// Reads one line into `out`; returns false after recording a problem.
class LineParser {
 public:
  LineParser(const std::string& file, int line, std::vector<Problem>& problems)
      : file_(file), line_(line), problems_(problems) {}

  bool parse(const std::string& text, Statement& out) {
    words_ = detail::split_words(text);
    const Word& head = words_.front();
    const std::string word = detail::upper(head.text);
    const auto& all = keywords();
    std::size_t index = 0;
    while (index < all.size() && all[index] != word) ++index;
    if (index == all.size()) {
      return fail(head.column, "unknown statement '" + head.text + "'" + base::did_you_mean(word, all));
    }
    out.op = static_cast<Op>(index);
    out.line = line_;
    out.column = head.column;
    switch (out.op) {
      case Op::MOVE:
      case Op::MOVES:
        return arity(1, 1) && position(1, out);
      case Op::APPRO:
      case Op::APPROS:
        return arity(2, 2) && position(1, out) && number(2, out, "a distance in mm", -1e6, 1e6);
      case Op::DEPART:
      case Op::DEPARTS:
        return arity(1, 1) && number(1, out, "a distance in mm", -1e6, 1e6);
      case Op::MOVEC:
        return arity(2, 3) && position(1, out) && position(2, out) && arc_orientation(out);
      case Op::OPEN:
      case Op::CLOSE:
      case Op::CONTINUE:
      case Op::STOP:
        return arity(0, 0);
      case Op::GRASP:
        return arity(0, 1) && (words_.size() < 2 || number(1, out, "a grip force in N above 0", 1e-9, 1e4));
      case Op::RELEASE:
        return arity(0, 1) && (words_.size() < 2 || number(1, out, "a depth in mm above 0", 1e-9, 1e4));
      case Op::SPEED:
        return arity(1, 1) && number(1, out, "a percentage from 0 (exclusive) to 100", 1e-9, 100);
      case Op::DELAY:
        return arity(1, 1) && number(1, out, "a number of seconds >= 0", 0, 1e6);
      case Op::FRAME:
        return frame(text, out);
    }
    return false;
  }

 private:
  bool fail(int column, const std::string& message) {
    problems_.push_back({{file_, line_, column}, message});
    return false;
  }

  bool arity(std::size_t least, std::size_t most) {
    const std::size_t given = words_.size() - 1;
    if (given >= least && given <= most) return true;
    const std::string& head = words_.front().text;
    if (given < least) {
      const int column = words_.back().column + static_cast<int>(words_.back().text.size());
      return fail(column, detail::upper(head) + " needs " + std::to_string(least) + " argument" +
                              (least == 1 ? "" : "s") + ", got " + std::to_string(given));
    }
    return fail(words_[most + 1].column, "unexpected '" + words_[most + 1].text + "' after " +
                                             detail::upper(head) + " (it takes at most " +
                                             std::to_string(most) + ")");
  }

  bool position(std::size_t i, Statement& out) {
    const Word& w = words_[i];
    if (!detail::is_name(w.text)) return fail(w.column, "expected a position name, got '" + w.text + "'");
    Term term;
    term.name = w.text;
    term.column = w.column;
    out.positions.push_back(term);
    return true;
  }

  bool number(std::size_t i, Statement& out, const char* what, double low, double high) {
    const Word& w = words_[i];
    const auto v = detail::parse_number(w.text);
    if (!v || *v < low || *v > high)
      return fail(w.column, std::string("expected ") + what + ", got '" + w.text + "'");
    out.number = *v;
    return true;
  }

  bool arc_orientation(Statement& out) {
    if (words_.size() < 4) return true;
    const std::string w = detail::upper(words_[3].text);
    if (w == "FIXED") {
      out.orientation = ArcOrientation::FIXED;
    } else if (w == "CENTRE" || w == "CENTER") {
      out.orientation = ArcOrientation::CENTRE;
    } else {
      return fail(words_[3].column, "MOVEC orientation must be FIXED or CENTRE, got '" + words_[3].text +
                                        "'" + base::did_you_mean(w, {"FIXED", "CENTRE"}));
    }
    return true;
  }

  // FRAME name = a * INV(b) * TRANS(x, y, z, roll, pitch, yaw)   |   FRAME name = FRAME(origin, on_x, in_xy)
  bool frame(const std::string& text, Statement& out) {
    if (words_.size() < 2) return fail(words_[0].column + 5, "FRAME needs a name, '=' and a definition");
    const auto eq = text.find('=');
    const auto name_start = static_cast<std::size_t>(words_[1].column - 1);
    const std::string name =
        text.substr(name_start, (eq == std::string::npos ? text.size() : eq) - name_start);
    const std::string trimmed = name.substr(0, name.find_last_not_of(" \t") + 1);
    if (!detail::is_name(trimmed))
      return fail(words_[1].column, "expected a frame name, got '" + trimmed + "'");
    if (eq == std::string::npos)
      return fail(static_cast<int>(text.size()) + 1, "FRAME needs '=' after the name");
    out.frame_name = trimmed;
    text_ = text;
    pos_ = eq + 1;
    skip_space();
    if (pos_ >= text_.size()) return fail(static_cast<int>(pos_) + 1, "FRAME needs a definition after '='");
    if (peek_call("FRAME")) {
      out.frame.kind = FrameExpr::Kind::THREE_POINTS;
      std::vector<std::string> args;
      std::vector<int> columns;
      if (!call_args(args, columns)) return false;
      if (args.size() != 3)
        return fail(columns.front(),
                    "FRAME(origin, on_x, in_xy) takes 3 positions, got " + std::to_string(args.size()));
      for (std::size_t i = 0; i < 3; ++i) {
        if (!detail::is_name(args[i]))
          return fail(columns[i], "expected a position name, got '" + args[i] + "'");
        out.frame.terms.push_back(Term{args[i], {}, false, columns[i]});
      }
      return at_end();
    }
    while (true) {
      Term term;
      if (!this->term(term)) return false;
      out.frame.terms.push_back(term);
      skip_space();
      if (pos_ >= text_.size()) return true;
      if (text_[pos_] != '*')
        return fail(static_cast<int>(pos_) + 1,
                    "expected '*' between frame terms, got '" + std::string(1, text_[pos_]) + "'");
      ++pos_;
      skip_space();
    }
  }

  bool term(Term& out) {
    out.column = static_cast<int>(pos_) + 1;
    std::vector<std::string> args;
    std::vector<int> columns;
    if (peek_call("TRANS")) {
      if (!call_args(args, columns)) return false;
      if (args.size() != 6)
        return fail(out.column,
                    "TRANS(x, y, z, roll, pitch, yaw) takes 6 numbers, got " + std::to_string(args.size()));
      for (std::size_t i = 0; i < 6; ++i) {
        const auto v = detail::parse_number(args[i]);
        if (!v) return fail(columns[i], "expected a number, got '" + args[i] + "'");
        out.literal.push_back(*v);
      }
      return true;
    }
    if (peek_call("INV")) {
      if (!call_args(args, columns)) return false;
      if (args.size() != 1 || !detail::is_name(args[0]))
        return fail(out.column, "INV takes one position name");
      out.name = args[0];
      out.inverse = true;
      return true;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) &&
           text_[pos_] != '*')
      ++pos_;
    out.name = text_.substr(start, pos_ - start);
    if (!detail::is_name(out.name))
      return fail(out.column, "expected a position name, got '" + out.name + "'");
    return true;
  }

  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }

  bool peek_call(const std::string& function) {
    std::size_t p = pos_;
    std::string word;
    while (p < text_.size() && std::isalpha(static_cast<unsigned char>(text_[p]))) word += text_[p++];
    while (p < text_.size() && std::isspace(static_cast<unsigned char>(text_[p]))) ++p;
    if (detail::upper(word) != function || p >= text_.size() || text_[p] != '(') return false;
    pos_ = p;
    return true;
  }

  // At '(': reads comma-separated arguments up to ')'.
  bool call_args(std::vector<std::string>& args, std::vector<int>& columns) {
    const std::size_t open = pos_++;
    const auto close = text_.find(')', pos_);
    if (close == std::string::npos) return fail(static_cast<int>(open) + 1, "unclosed '('");
    std::size_t start = pos_;
    while (start <= close) {
      auto comma = text_.find(',', start);
      if (comma == std::string::npos || comma > close) comma = close;
      std::string arg = text_.substr(start, comma - start);
      const auto first = arg.find_first_not_of(" \t");
      columns.push_back(static_cast<int>(start + (first == std::string::npos ? 0 : first)) + 1);
      arg = first == std::string::npos ? "" : arg.substr(first, arg.find_last_not_of(" \t") - first + 1);
      args.push_back(arg);
      start = comma + 1;
    }
    pos_ = close + 1;
    return true;
  }

  bool at_end() {
    skip_space();
    if (pos_ < text_.size())
      return fail(static_cast<int>(pos_) + 1, "unexpected '" + text_.substr(pos_) + "'");
    return true;
  }

  const std::string& file_;
  int line_;
  std::vector<Problem>& problems_;
  std::vector<Word> words_;
  std::string text_;
  std::size_t pos_ = 0;
};

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string term_text(const Term& term) {
  if (!term.literal.empty()) {
    std::string out = "TRANS(";
    for (std::size_t i = 0; i < term.literal.size(); ++i)
      out += (i ? ", " : "") + number_text(term.literal[i]);
    return out + ")";
  }
  return term.inverse ? "INV(" + term.name + ")" : term.name;
}

}  // namespace

ProgramParse parse_program(const std::string& text, const std::string& file) {
  ProgramParse result;
  Program program;
  program.file = file;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    const std::string code = detail::strip_comment(raw);
    if (code.find_first_not_of(" \t") == std::string::npos) continue;
    Statement statement;
    if (LineParser(file, line, result.problems).parse(code, statement))
      program.statements.push_back(statement);
  }
  if (result.problems.empty()) result.program = std::move(program);
  return result;
}

ProgramParse load_program(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ProgramParse result;
    result.problems.push_back({{path, 0, 0}, "cannot read the sequence program"});
    return result;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_program(buffer.str(), path);
}

std::vector<const Term*> referenced_positions(const Statement& statement) {
  std::vector<const Term*> out;
  for (const auto& t : statement.positions) out.push_back(&t);
  for (const auto& t : statement.frame.terms) {
    if (!t.name.empty()) out.push_back(&t);
  }
  return out;
}

std::string to_text(const Program& program) {
  std::string out;
  for (const auto& s : program.statements) {
    std::string line = keyword(s.op);
    for (const auto& p : s.positions) line += " " + p.name;
    if (s.op == Op::MOVEC) line += s.orientation == ArcOrientation::CENTRE ? " CENTRE" : " FIXED";
    if (s.op == Op::FRAME) {
      line += " " + s.frame_name + " = ";
      if (s.frame.kind == FrameExpr::Kind::THREE_POINTS) {
        line += "FRAME(" + s.frame.terms[0].name + ", " + s.frame.terms[1].name + ", " +
                s.frame.terms[2].name + ")";
      } else {
        for (std::size_t i = 0; i < s.frame.terms.size(); ++i)
          line += (i ? " * " : "") + term_text(s.frame.terms[i]);
      }
    }
    if (s.number) line += " " + number_text(*s.number);
    out += line + "\n";
  }
  return out;
}

}  // namespace cellnet::robot
