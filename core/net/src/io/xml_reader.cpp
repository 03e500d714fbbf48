// A hand-written XML reader sized for PNML (see detail/xml_reader.hpp). Every error carries the line.
#include "io/xml_reader.hpp"

#include <cstdint>

namespace cellnet::net::detail {

const std::string* XmlElement::attribute(std::string_view key) const {
  for (const auto& [k, v] : attributes) {
    if (k == key) return &v;
  }
  return nullptr;
}

const XmlElement* XmlElement::child(std::string_view key) const {
  for (const auto& c : children) {
    if (c.name == key) return &c;
  }
  return nullptr;
}

namespace {

struct XmlError {
  int line;
  std::string message;
};

class XmlParser {
 public:
  explicit XmlParser(std::string_view text) : text_(text) {}

  XmlParseResult run() {
    XmlParseResult result;
    if (const std::size_t nul = text_.find('\0'); nul != std::string_view::npos) {
      // XML has no NUL character anywhere; refuse it before it can reach a label or an attribute.
      for (std::size_t i = 0; i < nul; ++i) line_ += text_[i] == '\n' ? 1 : 0;
      error("NUL character in the document");
      return fail(result);
    }
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
    skip_misc(true);
    if (failed()) return fail(result);
    if (at_end() || peek() != '<') {
      error("expected the root element");
      return fail(result);
    }
    XmlElement root;
    if (!element(root, 1)) return fail(result);
    skip_misc(false);
    if (failed()) return fail(result);
    if (!at_end()) {
      error("unexpected content after the root element");
      return fail(result);
    }
    result.root = std::move(root);
    return result;
  }

 private:
  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return text_[pos_]; }
  bool starts_with(std::string_view s) const { return text_.substr(pos_, s.size()) == s; }
  bool failed() const { return error_.has_value(); }
  void error(std::string message) {
    if (!error_) error_ = XmlError{line_, std::move(message)};
  }
  XmlParseResult fail(XmlParseResult& r) {
    r.root.reset();
    r.error_line = error_ ? error_->line : line_;
    r.error = error_ ? error_->message : "malformed XML";
    return std::move(r);
  }
  void advance(std::size_t n = 1) {
    for (std::size_t i = 0; i < n && pos_ < text_.size(); ++i) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  void skip_space() {
    while (!at_end() && is_space(peek())) advance();
  }
  static bool is_name_char(char c) {
    return !(is_space(c) || c == '/' || c == '>' || c == '<' || c == '=' || c == '"' || c == '\'' || c == '&' ||
             c == '?' || c == '!' || c == '\0');
  }

  /// Skips up to and past `end`; false (with an error) when the input ends first.
  bool skip_past(std::string_view end, const char* what) {
    const int start_line = line_;
    const std::size_t found = text_.find(end, pos_);
    if (found == std::string_view::npos) {
      line_ = start_line;
      error(std::string("unterminated ") + what);
      return false;
    }
    advance(found + end.size() - pos_);
    return true;
  }

  /// Whitespace, comments and processing instructions between top-level constructs.
  void skip_misc(bool prolog) {
    while (!failed()) {
      skip_space();
      if (starts_with("<?")) {
        skip_past("?>", "processing instruction");
      } else if (starts_with("<!--")) {
        skip_past("-->", "comment");
      } else if (starts_with("<!DOCTYPE") || starts_with("<!doctype")) {
        if (!prolog) {
          error("DOCTYPE after the root element");
          return;
        }
        error("DOCTYPE declarations are not supported in PNML");
        return;
      } else {
        return;
      }
    }
  }

  std::string name() {
    const std::size_t start = pos_;
    while (!at_end() && is_name_char(peek())) advance();
    return std::string(text_.substr(start, pos_ - start));
  }

  static std::string local(const std::string& qualified) {
    const auto colon = qualified.rfind(':');
    return colon == std::string::npos ? qualified : qualified.substr(colon + 1);
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  /// Decodes one entity at '&' into `out`.
  bool entity(std::string& out) {
    const std::size_t semi = text_.find(';', pos_);
    if (semi == std::string_view::npos || semi - pos_ > 12) {
      error("'&' that does not start an entity (write &amp;)");
      return false;
    }
    const std::string_view body = text_.substr(pos_ + 1, semi - pos_ - 1);
    if (body == "lt") {
      out += '<';
    } else if (body == "gt") {
      out += '>';
    } else if (body == "amp") {
      out += '&';
    } else if (body == "quot") {
      out += '"';
    } else if (body == "apos") {
      out += '\'';
    } else if (body.size() >= 2 && body[0] == '#') {
      std::uint32_t cp = 0;
      const bool hex = body[1] == 'x' || body[1] == 'X';
      const std::string_view digits = body.substr(hex ? 2 : 1);
      if (digits.empty()) {
        error("empty character reference");
        return false;
      }
      for (char c : digits) {
        std::uint32_t d = 0;
        if (c >= '0' && c <= '9') {
          d = static_cast<std::uint32_t>(c - '0');
        } else if (hex && c >= 'a' && c <= 'f') {
          d = static_cast<std::uint32_t>(c - 'a' + 10);
        } else if (hex && c >= 'A' && c <= 'F') {
          d = static_cast<std::uint32_t>(c - 'A' + 10);
        } else {
          error("bad character reference '&" + std::string(body) + ";'");
          return false;
        }
        cp = cp * (hex ? 16U : 10U) + d;
        if (cp > 0x10FFFF) break;
      }
      if (cp == 0 || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
        error("character reference '&" + std::string(body) + ";' is not a valid character");
        return false;
      }
      append_utf8(out, cp);
    } else {
      error("unknown entity '&" + std::string(body) + ";'");
      return false;
    }
    advance(semi + 1 - pos_);
    return true;
  }

  bool attribute_value(std::string& out) {
    if (at_end() || (peek() != '"' && peek() != '\'')) {
      error("attribute value must be quoted");
      return false;
    }
    const char quote = peek();
    advance();
    while (true) {
      if (at_end()) {
        error("unterminated attribute value");
        return false;
      }
      const char c = peek();
      if (c == quote) {
        advance();
        return true;
      }
      if (c == '<') {
        error("'<' inside an attribute value");
        return false;
      }
      if (c == '&') {
        if (!entity(out)) return false;
        continue;
      }
      out += c;
      advance();
    }
  }

  bool element(XmlElement& out, int depth) {
    if (depth > MAX_XML_DEPTH) {
      error("elements nested deeper than " + std::to_string(MAX_XML_DEPTH) + " levels");
      return false;
    }
    out.line = line_;
    advance();  // '<'
    const std::string qualified = name();
    if (qualified.empty()) {
      error("expected an element name after '<'");
      return false;
    }
    out.name = local(qualified);
    while (true) {
      const bool had_space = !at_end() && is_space(peek());
      skip_space();
      if (at_end()) {
        error("unterminated start tag <" + qualified + ">");
        return false;
      }
      if (starts_with("/>")) {
        advance(2);
        return true;
      }
      if (peek() == '>') {
        advance();
        break;
      }
      if (!had_space) {
        error("expected whitespace, '>' or '/>' in tag <" + qualified + ">");
        return false;
      }
      std::string key = name();
      if (key.empty()) {
        error("unexpected character '" + std::string(1, peek()) + "' in tag <" + qualified + ">");
        return false;
      }
      skip_space();
      if (at_end() || peek() != '=') {
        error("attribute '" + key + "' has no value");
        return false;
      }
      advance();
      skip_space();
      std::string value;
      if (!attribute_value(value)) return false;
      key = local(key) == key || key.rfind("xmlns", 0) == 0 ? key : local(key);
      if (out.attribute(key) != nullptr) {
        error("attribute '" + key + "' given twice");
        return false;
      }
      out.attributes.emplace_back(std::move(key), std::move(value));
    }
    // Content.
    while (true) {
      if (at_end()) {
        error("element <" + qualified + "> (line " + std::to_string(out.line) + ") is not closed");
        return false;
      }
      const char c = peek();
      if (c == '<') {
        if (starts_with("</")) {
          advance(2);
          const std::string closing = name();
          if (closing != qualified) {
            error("</" + closing + "> closes <" + qualified + "> opened on line " + std::to_string(out.line));
            return false;
          }
          skip_space();
          if (at_end() || peek() != '>') {
            error("expected '>' after </" + closing);
            return false;
          }
          advance();
          return true;
        }
        if (starts_with("<!--")) {
          if (!skip_past("-->", "comment")) return false;
          continue;
        }
        if (starts_with("<![CDATA[")) {
          advance(9);
          const std::size_t end = text_.find("]]>", pos_);
          if (end == std::string_view::npos) {
            error("unterminated CDATA section");
            return false;
          }
          out.text.append(text_.substr(pos_, end - pos_));
          advance(end + 3 - pos_);
          continue;
        }
        if (starts_with("<?")) {
          if (!skip_past("?>", "processing instruction")) return false;
          continue;
        }
        if (starts_with("<!")) {
          error("unsupported markup declaration inside <" + qualified + ">");
          return false;
        }
        out.children.emplace_back();
        if (!element(out.children.back(), depth + 1)) return false;
        continue;
      }
      if (c == '&') {
        if (!entity(out.text)) return false;
        continue;
      }
      if (c == '\0') {
        error("NUL character in the document");
        return false;
      }
      out.text += c;
      advance();
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::optional<XmlError> error_;
};

}  // namespace

XmlParseResult parse_xml(std::string_view text) { return XmlParser(text).run(); }

}  // namespace cellnet::net::detail
