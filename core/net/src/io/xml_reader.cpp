// SPDX-License-Identifier: Apache-2.0
// PNML's XML through expat (Debian libexpat1-dev; see io/xml_reader.hpp). Expat owns well-formedness, UTF-8
// validation, character references and line/column counting; this file builds the element tree the PNML reader
// walks, and refuses what PNML has no use for: a DOCTYPE (so no entity is ever declared: "billion laughs" and
// external entities are refused at the '<!DOCTYPE', before any of it is read), encodings other than UTF-8,
// US-ASCII and ISO-8859-1, and nesting deeper than MAX_XML_DEPTH.
#include "io/xml_reader.hpp"

#include <expat.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>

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

bool same_name(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

bool one_of(std::string_view name, std::initializer_list<std::string_view> names) {
  for (auto n : names) {
    if (same_name(name, n)) return true;
  }
  return false;
}

/// What a declared encoding means here (its IANA names and aliases, and the usual misspelling UTF8).
enum class Encoding { UTF8, ASCII, LATIN1, REFUSED };

Encoding encoding_named(std::string_view declared) {
  if (one_of(declared, {"UTF-8", "UTF8", "csUTF8"})) return Encoding::UTF8;
  if (one_of(declared, {"US-ASCII", "ASCII", "ANSI_X3.4-1968", "ANSI_X3.4-1986", "ISO646-US", "ISO_646.irv:1991",
                        "iso-ir-6", "us", "IBM367", "cp367", "csASCII"}))
    return Encoding::ASCII;
  if (one_of(declared, {"ISO-8859-1", "ISO_8859-1", "ISO_8859-1:1987", "ISO8859-1", "iso-ir-100", "latin1", "l1",
                        "IBM819", "CP819", "csISOLatin1"}))
    return Encoding::LATIN1;
  return Encoding::REFUSED;
}

std::string local(const char* qualified) {
  const std::string_view q(qualified);
  const auto colon = q.rfind(':');
  return std::string(colon == std::string_view::npos ? q : q.substr(colon + 1));
}

template <typename Count>
int clamp_int(Count n) {
  return n > static_cast<Count>(std::numeric_limits<int>::max()) ? std::numeric_limits<int>::max()
                                                                 : static_cast<int>(n);
}

/// One pass of expat over the document, building the tree; `encoding` is the one expat decodes with (the
/// document's declaration is checked, not obeyed: a UTF-16 file cannot slip in through it).
class TreeBuilder {
 public:
  TreeBuilder(std::string_view text, const char* encoding) : text_(text), parser_(XML_ParserCreate(encoding)) {}
  TreeBuilder(const TreeBuilder&) = delete;
  TreeBuilder& operator=(const TreeBuilder&) = delete;
  ~TreeBuilder() {
    if (parser_ != nullptr) XML_ParserFree(parser_);
  }

  /// Parses; afterwards result() or wants_latin1().
  void run() {
    if (parser_ == nullptr) {
      fail_at(0, 0, "out of memory");
      return;
    }
    XML_SetUserData(parser_, this);
    XML_SetElementHandler(parser_, &TreeBuilder::on_start, &TreeBuilder::on_end);
    XML_SetCharacterDataHandler(parser_, &TreeBuilder::on_text);
    XML_SetXmlDeclHandler(parser_, &TreeBuilder::on_xml_decl);
    XML_SetStartDoctypeDeclHandler(parser_, &TreeBuilder::on_doctype);
    // Never reached while a DOCTYPE is refused at its start; kept so that relaxing that refusal cannot let an
    // entity declaration through unnoticed.
    XML_SetEntityDeclHandler(parser_, &TreeBuilder::on_entity_decl);
    XML_SetParamEntityParsing(parser_, XML_PARAM_ENTITY_PARSING_NEVER);
    const auto status = XML_Parse(parser_, text_.data(), static_cast<int>(text_.size()), XML_TRUE);
    if (error_ || latin1_wanted_) return;
    if (status != XML_STATUS_OK) {
      expat_error();
      return;
    }
    if (ascii_declared_) refuse_non_ascii();
  }

  /// True when the document declared ISO-8859-1 and must be parsed again with that encoding.
  [[nodiscard]] bool wants_latin1() const { return latin1_wanted_ && !error_; }

  XmlParseResult result() {
    XmlParseResult r;
    if (error_) {
      r.error_line = error_line_;
      r.error_column = error_column_;
      r.error = std::move(*error_);
      return r;
    }
    r.root = std::move(root_);
    return r;
  }

  /// Parses a second time as ISO-8859-1 (its declaration is then taken as it is).
  void decode_as_latin1() { decoding_latin1_ = true; }

 private:
  static TreeBuilder& self(void* data) { return *static_cast<TreeBuilder*>(data); }

  [[nodiscard]] int line() const { return clamp_int(XML_GetCurrentLineNumber(parser_)); }
  [[nodiscard]] int column() const { return clamp_int(XML_GetCurrentColumnNumber(parser_)) + 1; }

  /// Brings position_line_/position_column_ to the start of the construct expat reports now, counting as expat
  /// does (CR LF, CR and LF each end a line; a column is a character) but only over the bytes since the last call,
  /// and line ends with memchr: expat's own XML_GetCurrentLineNumber costs a twelfth of a large model's load.
  void advance_position() {
    const XML_Index at = XML_GetCurrentByteIndex(parser_);
    if (at >= 0) advance_position_to(static_cast<std::size_t>(at));
  }

  /// advance_position() to byte offset `to` (never backwards).
  void advance_position_to(std::size_t to) {
    const std::size_t target = std::min(to, text_.size());
    if (target <= position_offset_) return;
    if (has_cr_) {
      advance_position_bytewise(target);
      return;
    }
    const char* const begin = text_.data();
    std::size_t from = position_offset_;
    while (const void* found = std::memchr(begin + from, '\n', target - from)) {
      ++position_line_;
      position_column_ = 1;
      from = static_cast<std::size_t>(static_cast<const char*>(found) - begin) + 1;
    }
    position_column_ += characters(from, target);
    position_offset_ = target;
  }

  /// Characters in the bytes [from, to) of one line.
  [[nodiscard]] std::uint64_t characters(std::size_t from, std::size_t to) const {
    if (decoding_latin1_) return to - from;  // one byte a character
    std::uint64_t n = 0;
    for (std::size_t i = from; i < to; ++i) n += (static_cast<unsigned char>(text_[i]) & 0xC0U) != 0x80U ? 1 : 0;
    return n;
  }

  /// advance_position() for a document with CRs in it, one byte at a time.
  void advance_position_bytewise(std::size_t target) {
    for (; position_offset_ < target; ++position_offset_) {
      const auto c = static_cast<unsigned char>(text_[position_offset_]);
      const bool ends_line = c == '\r' || (c == '\n' && !after_cr_);
      after_cr_ = c == '\r';
      if (ends_line) {
        ++position_line_;
        position_column_ = 1;
      } else if (c != '\n') {
        position_column_ += characters(position_offset_, position_offset_ + 1);
      }
    }
  }

  void fail_at(int at_line, int at_column, std::string message) {
    if (error_) return;
    error_line_ = at_line;
    error_column_ = at_column;
    error_ = std::move(message);
  }
  /// Refuses at the construct being reported and stops expat.
  void refuse(std::string message) {
    fail_at(line(), column(), std::move(message));
    XML_StopParser(parser_, XML_FALSE);
  }

  static void XMLCALL on_start(void* data, const XML_Char* name, const XML_Char** attributes) noexcept {
    TreeBuilder& b = self(data);
    try {
      b.start(name, attributes);
    } catch (const std::bad_alloc&) {
      b.refuse("out of memory");
    }
  }
  static void XMLCALL on_end(void* data, const XML_Char*) noexcept {
    TreeBuilder& b = self(data);
    if (!b.open_.empty()) b.open_.pop_back();
  }
  static void XMLCALL on_text(void* data, const XML_Char* s, int len) noexcept {
    TreeBuilder& b = self(data);
    if (b.open_.empty() || len <= 0) return;
    try {
      b.open_.back()->text.append(s, static_cast<std::size_t>(len));
    } catch (const std::bad_alloc&) {
      b.refuse("out of memory");
    }
  }
  static void XMLCALL on_xml_decl(void* data, const XML_Char*, const XML_Char* encoding, int) noexcept {
    TreeBuilder& b = self(data);
    if (encoding == nullptr) return;  // no declaration of its own: UTF-8, as XML says
    try {
      b.declared(encoding);
    } catch (const std::bad_alloc&) {
      b.refuse("out of memory");
    }
  }
  static void XMLCALL on_doctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) noexcept {
    self(data).refuse_at_markup("<!DOCTYPE",
        "DOCTYPE declarations are not supported in PNML (they could declare entities, whose expansion is how "
        "'billion laughs' and external-entity attacks work)");
  }
  static void XMLCALL on_entity_decl(void* data, const XML_Char*, int, const XML_Char*, int, const XML_Char*,
                                     const XML_Char*, const XML_Char*, const XML_Char*) noexcept {
    self(data).refuse("entity declarations are not supported in PNML");
  }

  /// Refuses at the `<!...` that expat is inside of now (it reports a declaration once it has read its name).
  void refuse_at_markup(std::string_view opening, std::string message) {
    const XML_Index at = XML_GetCurrentByteIndex(parser_);
    const std::size_t here = at < 0 ? 0 : std::min(static_cast<std::size_t>(at), text_.size());
    const std::size_t open = text_.substr(0, here + 1).rfind(opening);
    if (open == std::string_view::npos || open < position_offset_) {
      refuse(std::move(message));
      return;
    }
    advance_position_to(open);
    fail_at(clamp_int(position_line_), clamp_int(position_column_), std::move(message));
    XML_StopParser(parser_, XML_FALSE);
  }

  void start(const XML_Char* name, const XML_Char** attributes) {
    if (static_cast<int>(open_.size()) >= MAX_XML_DEPTH) {
      refuse("elements nested deeper than " + std::to_string(MAX_XML_DEPTH) + " levels");
      return;
    }
    XmlElement* element = nullptr;
    if (open_.empty()) {
      root_.emplace();
      element = &*root_;
    } else {
      // Only the innermost open element's children grow, so the pointers to its ancestors stay valid.
      element = &open_.back()->children.emplace_back();
    }
    element->name = local(name);
    advance_position();
    element->line = clamp_int(position_line_);
    element->column = clamp_int(position_column_);
    std::size_t count = 0;
    while (attributes[2 * count] != nullptr) ++count;
    element->attributes.reserve(count);
    for (const XML_Char** a = attributes; *a != nullptr; a += 2) {
      const std::string_view qualified(a[0]);
      // Namespace declarations keep their prefix; other attributes are known by their local name.
      std::string key = qualified.rfind("xmlns", 0) == 0 ? std::string(qualified) : local(a[0]);
      if (element->attribute(key) != nullptr) {
        refuse("attribute '" + key + "' given twice in <" + std::string(name) + ">");
        return;
      }
      element->attributes.emplace_back(std::move(key), std::string(a[1]));
    }
    open_.push_back(element);
  }

  void declared(std::string_view name) {
    switch (encoding_named(name)) {
      case Encoding::UTF8:
        return;
      case Encoding::ASCII:
        ascii_declared_ = true;
        return;
      case Encoding::LATIN1:
        if (!decoding_latin1_) {
          latin1_wanted_ = true;
          XML_StopParser(parser_, XML_FALSE);
        }
        return;
      case Encoding::REFUSED:
        break;
    }
    refuse("encoding '" + std::string(name) +
           "' is not supported: cellnet reads PNML in UTF-8 (US-ASCII and ISO-8859-1 too); convert the file, "
           "e.g. iconv -f " +
           std::string(name) + " -t UTF-8");
  }

  /// Expat's own refusal, with what the tree being built knows about it.
  void expat_error() {
    const XML_Error code = XML_GetErrorCode(parser_);
    const XML_Index at = XML_GetCurrentByteIndex(parser_);
    std::size_t offset = at < 0 ? text_.size() : std::min(static_cast<std::size_t>(at), text_.size());
    // Expat points at the name of a mismatched end tag; the tag starts two bytes before.
    const bool end_tag = code == XML_ERROR_TAG_MISMATCH && offset >= 2 && text_.substr(offset - 2, 2) == "</";
    if (end_tag) offset -= 2;
    std::string message = XML_ErrorString(code);
    const std::string_view rest = text_.substr(offset);
    if (end_tag && !open_.empty()) {
      std::size_t end = 2;
      while (end < rest.size() && rest[end] != '>' && rest[end] != ' ' && rest[end] != '\t' && rest[end] != '\n' &&
             rest[end] != '\r')
        ++end;
      const XmlElement& open = *open_.back();
      message += ": " + std::string(rest.substr(0, end)) + "> closes <" + open.name + "> opened on line " +
                 std::to_string(open.line);
    } else if (code == XML_ERROR_NO_ELEMENTS && !open_.empty()) {
      const XmlElement& open = *open_.back();
      message += ": element <" + open.name + "> opened on line " + std::to_string(open.line) + " is not closed";
    } else if (code == XML_ERROR_UNDEFINED_ENTITY) {
      message += " (PNML knows &lt; &gt; &amp; &quot; &apos; and character references; write '&' as &amp;)";
    } else if (code == XML_ERROR_INVALID_TOKEN && !rest.empty() && rest.front() == '\0') {
      message += ": a NUL character";
    } else if (code == XML_ERROR_INVALID_TOKEN && !rest.empty() && !decoding_latin1_ &&
               static_cast<unsigned char>(rest.front()) >= 0x80) {
      message += ": invalid UTF-8";
    }
    if (end_tag && offset >= position_offset_) {
      advance_position_to(offset);
      fail_at(clamp_int(position_line_), clamp_int(position_column_), std::move(message));
      return;
    }
    fail_at(line(), column(), std::move(message));
  }

  /// A document declared US-ASCII holds only bytes below 0x80 (expat read it as UTF-8, a superset).
  void refuse_non_ascii() {
    int at_line = 1;
    int at_column = 1;
    for (const char c : text_) {
      if (static_cast<unsigned char>(c) >= 0x80) {
        fail_at(at_line, at_column, "a byte above 0x7F in a document declared US-ASCII (declare UTF-8)");
        root_.reset();
        return;
      }
      if (c == '\n') {
        ++at_line;
        at_column = 1;
      } else {
        ++at_column;
      }
    }
  }

  std::string_view text_;
  XML_Parser parser_;
  std::optional<XmlElement> root_;
  std::vector<XmlElement*> open_;
  std::optional<std::string> error_;
  int error_line_ = 0;
  int error_column_ = 0;
  std::size_t position_offset_ = 0;  ///< the byte advance_position() counted up to
  std::uint64_t position_line_ = 1;
  std::uint64_t position_column_ = 1;
  bool after_cr_ = false;
  bool has_cr_ = text_.find('\r') != std::string_view::npos;
  bool ascii_declared_ = false;
  bool latin1_wanted_ = false;
  bool decoding_latin1_ = false;
};

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

}  // namespace

XmlParseResult parse_xml(std::string_view text) {
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return XmlParseResult{std::nullopt, 0, 0, "the document is larger than 2 GiB"};
  }
  // A byte order mark of UTF-16 or UTF-32: expat would decode it, cellnet promises UTF-8 text.
  if (starts_with(text, "\xFE\xFF") || starts_with(text, "\xFF\xFE") || starts_with(text, std::string_view("\0\0\xFE\xFF", 4))) {
    return XmlParseResult{std::nullopt, 1, 1,
                          "the document is UTF-16 or UTF-32 (byte order mark): cellnet reads PNML in UTF-8; convert "
                          "it, e.g. iconv -f UTF-16 -t UTF-8"};
  }
  TreeBuilder utf8(text, "UTF-8");
  utf8.run();
  if (!utf8.wants_latin1()) return utf8.result();
  TreeBuilder latin1(text, "ISO-8859-1");
  latin1.decode_as_latin1();
  latin1.run();
  return latin1.result();
}

}  // namespace cellnet::net::detail
