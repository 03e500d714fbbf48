// SPDX-License-Identifier: Apache-2.0
#pragma once
// PNML's XML, parsed by expat into a small element tree: elements, attributes, character data (CDATA included),
// the predefined and numeric entities. No DTD: a DOCTYPE is refused, so no entity can be declared and none can
// expand. UTF-8 (or US-ASCII, or ISO-8859-1, which expat decodes to UTF-8); the text in the tree is always valid
// UTF-8. Never throws; the tree's depth is bounded.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cellnet::net::detail {

/// One element with its attributes, its own character data and its children, and where its start tag begins.
struct XmlElement {
  std::string name;  ///< local name (a namespace prefix is dropped)
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  ///< the character data directly inside, concatenated
  std::vector<XmlElement> children;
  int line = 0;    ///< 1-based line of the start tag's '<'
  int column = 0;  ///< 1-based column (in characters) of the start tag's '<'

  /// The value of an attribute, or nullptr.
  [[nodiscard]] const std::string* attribute(std::string_view key) const;
  /// The first child element with this local name, or nullptr.
  [[nodiscard]] const XmlElement* child(std::string_view key) const;
};

/// The document's root element, or the place and message of the first problem.
struct XmlParseResult {
  std::optional<XmlElement> root;
  int error_line = 0;    ///< 1-based; 0 when the problem has no place (the whole document)
  int error_column = 0;  ///< 1-based, in characters; 0 when unknown
  std::string error;
};

/// Elements nested deeper than this are refused (keeps recursion over the tree bounded on hostile input).
inline constexpr int MAX_XML_DEPTH = 200;

/// Parses a whole XML document.
XmlParseResult parse_xml(std::string_view text);

}  // namespace cellnet::net::detail
