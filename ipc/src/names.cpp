// SPDX-License-Identifier: Apache-2.0
#include "cellnet/ipc/names.hpp"

namespace cellnet::ipc {
namespace {

bool valid_name_part(std::string_view part) {
  if (part.empty() || part.size() > 64) {
    return false;
  }
  for (const char c : part) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string segment_name(std::string_view cell, std::string_view controller) {
  if (const auto dot = cell.find('.'); controller.empty() && dot != std::string_view::npos) {
    return segment_name(cell.substr(0, dot), cell.substr(dot + 1));  // `CELL.CONTROLLER`: one part of a split cell
  }
  if (!valid_name_part(cell) || (!controller.empty() && !valid_name_part(controller))) {
    return {};
  }
  std::string name = "cellnet." + std::string(cell);
  if (!controller.empty()) {
    name += "." + std::string(controller);
  }
  return name;
}

std::string segment_path(std::string_view segment) { return std::string(shm_directory).append(segment); }

std::string control_socket_path(std::string_view segment) { return segment_path(segment) + ".sock"; }

}  // namespace cellnet::ipc
