// SPDX-License-Identifier: Apache-2.0
#include "cell_client.hpp"

#include <filesystem>
#include <iostream>

#include "cellnet/base/text_file.hpp"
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
    if (answer.error().code == ipc::ErrorCode::PERMISSION_DENIED) {
      // The kernel refused the connection; said the same way as the cell's own refusal of a user.
      result = {{"code", "permission_denied"}, {"message", answer.error().message}};
      std::cerr << "cellnet: cell '" << cell << "': " << answer.error().message << "\n";
      return REFUSED;
    }
    std::cerr << "cellnet: cell '" << cell << "': " << answer.error().message << "\n";
    return RUNTIME_FAULT;
  }
  const auto& a = answer.value();
  if (!a.value("ok", false)) {
    const auto& error = a.contains("error") && a["error"].is_object() ? a["error"] : nlohmann::json::object();
    result = error;
    std::cerr << "cellnet: cell '" << cell << "' refused " << verb << ": " << error.value("message", "no reason given")
              << "\n";
    return REFUSED;
  }
  result = a.contains("result") ? a["result"] : nlohmann::json{};
  return OK;
}

int print_json_answer(int rc, const std::string& cell, const nlohmann::json& result) {
  if (rc == OK) {
    std::cout << result.dump() << "\n";
  } else if (rc == REFUSED) {
    std::cout << nlohmann::json{{"error", result}}.dump() << "\n";
  } else if (rc == NO_CELL) {
    std::cout << nlohmann::json{{"error", {{"code", "no_such_cell"}, {"message", "no running cell named '" + cell + "'"}}}}
                     .dump()
              << "\n";
  } else if (rc == RUNTIME_FAULT) {
    std::cout << nlohmann::json{{"error", {{"code", "not_answering"}, {"message", "cell '" + cell + "' did not answer"}}}}
                     .dump()
              << "\n";
  }
  return rc;
}

bool add_reload_net(nlohmann::json& args, const std::string& net_file) {
  std::error_code error;
  const auto absolute = std::filesystem::absolute(net_file, error);
  args["path"] = error ? net_file : absolute.lexically_normal().string();
  auto text = base::read_text_file(net_file);
  if (!text) return false;
  if (text->size() + 1024 < ipc::max_control_request / 2) args["text"] = std::move(*text);
  return true;
}

}  // namespace cellnet::cli
