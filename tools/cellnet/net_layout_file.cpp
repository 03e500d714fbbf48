// SPDX-License-Identifier: Apache-2.0
#include "net_layout_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "cellnet/base/text_file.hpp"

namespace cellnet::cli {

namespace {

/// A coordinate to a tenth, without a trailing ".0" (a dragged node sits at fractions of a pixel).
std::string coordinate(double v) {
  char out[32];
  std::snprintf(out, sizeof out, "%.1f", v);
  std::string s = out;
  if (s.ends_with(".0")) s.resize(s.size() - 2);
  return s == "-0" ? "0" : s;
}

std::string layout_section(const LayoutPositions& positions) {
  std::string out = "layout:  # where the live page draws each place and transition (cellnet web: save layout)\n";
  // Ids quoted as JSON strings, which YAML reads as they are (`m/begin`, ids with a colon).
  for (const auto& [id, at] : positions) {
    out += "  " + nlohmann::json(id).dump() + ": [" + coordinate(at.first) + ", " + coordinate(at.second) + "]\n";
  }
  return out;
}

/// A line that belongs to the block of the top-level key above it: indented, or blank.
bool continues_block(std::string_view line) {
  return line.empty() || line[0] == ' ' || line[0] == '\t' || line[0] == '\r';
}

bool opens_layout(std::string_view line) {
  if (!line.starts_with("layout")) return false;
  const auto rest = line.substr(6);
  const auto colon = rest.find_first_not_of(" \t");
  return colon != std::string_view::npos && rest[colon] == ':';
}

}  // namespace

std::string with_layout(std::string_view text, const LayoutPositions& positions) {
  std::string out;
  bool replaced = false;
  bool in_layout = false;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::size_t next = end == std::string_view::npos ? text.size() : end + 1;
    const std::string_view line = text.substr(at, (end == std::string_view::npos ? text.size() : end) - at);
    at = next;
    if (in_layout && continues_block(line)) continue;
    in_layout = false;
    if (opens_layout(line)) {
      in_layout = true;
      if (!replaced) out += layout_section(positions);
      replaced = true;
      continue;
    }
    out += line;
    out += '\n';
  }
  if (!replaced) {
    if (!out.empty() && !out.ends_with("\n\n")) out += '\n';
    out += layout_section(positions);
  }
  return out;
}

std::string save_layout(const std::string& path, const LayoutPositions& positions) {
  const auto text = base::read_text_file(path);
  if (!text) return "cannot read the net file " + path;
  const std::string temporary = path + ".layout-tmp";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file << with_layout(*text, positions);
    if (!file.flush()) return "cannot write " + temporary;
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    return "cannot replace the net file " + path + ": " + error.message();
  }
  return "";
}

}  // namespace cellnet::cli
