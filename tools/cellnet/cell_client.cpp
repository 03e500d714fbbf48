#include "cell_client.hpp"

#include <iostream>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "cli.hpp"

namespace cellnet::cli {

int ask_cell(const std::string& cell, const std::string& verb, const nlohmann::json& args, nlohmann::json& result,
             std::chrono::milliseconds timeout) {
  const std::string segment = ipc::segment_name(cell);
  if (segment.empty()) {
    std::cerr << "cellnet: '" << cell << "' is not a cell name (letters, digits, '_' and '-')\n";
    return USAGE;
  }
  auto answer = ipc::control_request(ipc::control_socket_path(segment), {{"verb", verb}, {"args", args}}, timeout);
  if (!answer.ok()) {
    if (answer.error().code == ipc::ErrorCode::NO_SUCH_CELL) {
      std::cerr << "cellnet: no running cell named '" << cell << "'\n";
      return NO_CELL;
    }
    std::cerr << "cellnet: cell '" << cell << "': " << answer.error().message << "\n";
    return RUNTIME_FAULT;
  }
  const auto& a = answer.value();
  if (!a.value("ok", false)) {
    const auto& error = a.contains("error") ? a["error"] : nlohmann::json::object();
    std::cerr << "cellnet: cell '" << cell << "' refused " << verb << ": " << error.value("message", "no reason given")
              << "\n";
    return REFUSED;
  }
  result = a.contains("result") ? a["result"] : nlohmann::json{};
  return OK;
}

}  // namespace cellnet::cli
