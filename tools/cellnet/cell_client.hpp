// SPDX-License-Identifier: Apache-2.0
#pragma once
// Talking to a running cell through its control socket, with the exit codes of DESIGN.md.

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

namespace cellnet::cli {

/// Sends {"verb": VERB, "args": ARGS} to cell CELL. On success stores the result and returns OK; otherwise prints
/// the reason and returns NO_CELL (no such cell running) or REFUSED (the cell refused the request, or this user
/// may not use its socket: code permission_denied; the error object {"code", "message"} is then stored in result).
int ask_cell(const std::string& cell, const std::string& verb, const nlohmann::json& args, nlohmann::json& result,
             std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

/// The answer of a live verb on stdout for `--json`: the result when rc is OK, else {"error": {"code", "message"}}
/// (the cell's refusal, or no_such_cell / not_answering); returns rc.
int print_json_answer(int rc, const std::string& cell, const nlohmann::json& result);

/// Puts a net file into the `reload` verb's arguments: its absolute path, and its text when it fits a control
/// request, so the cell checks exactly what was read here (a larger one the cell reads itself from the path).
/// Returns false when the file cannot be read (the path is set all the same). Blocks on the read.
bool add_reload_net(nlohmann::json& args, const std::string& net_file);

}  // namespace cellnet::cli
