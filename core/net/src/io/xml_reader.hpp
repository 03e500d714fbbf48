#pragma once
// A small, strict XML reader for PNML: elements, attributes, character data, comments, CDATA, processing
// instructions and the predefined and numeric entities. No DTDs. Never throws, never recurses without bound.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cellnet::net::detail {

/// One element with its attributes, its own character data and its children, and the line it starts on.
struct XmlElement {
  std::string name;  ///< local name (a namespace prefix is dropped)
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  ///< the character data directly inside, concatenated
  std::vector<XmlElement> children;
  int line = 0;

  /// The value of an attribute, or nullptr.
  [[nodiscard]] const std::string* attribute(std::string_view key) const;
  /// The first child element with this local name, or nullptr.
  [[nodiscard]] const XmlElement* child(std::string_view key) const;
};

/// The document's root element, or the line and message of the first problem.
struct XmlParseResult {
  std::optional<XmlElement> root;
  int error_line = 0;
  std::string error;
};

/// Elements nested deeper than this are refused (keeps recursion bounded on hostile input).
inline constexpr int MAX_XML_DEPTH = 200;

/// Parses a whole XML document.
XmlParseResult parse_xml(std::string_view text);

}  // namespace cellnet::net::detail
