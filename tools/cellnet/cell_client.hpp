#pragma once
// Talking to a running cell through its control socket, with the exit codes of DESIGN.md.

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

namespace cellnet::cli {

/// Sends {"verb": VERB, "args": ARGS} to cell CELL. On success stores the result and returns OK; otherwise prints
/// the reason and returns NO_CELL (no such cell running) or REFUSED (the cell refused the request).
int ask_cell(const std::string& cell, const std::string& verb, const nlohmann::json& args, nlohmann::json& result,
             std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

}  // namespace cellnet::cli
