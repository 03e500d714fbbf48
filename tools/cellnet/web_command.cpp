// SPDX-License-Identifier: Apache-2.0
// `cellnet web CELL`: the live page of a running cell, served from beside the cell like `cellnet trace`;
// `cellnet web --replay RECORD`: the same page playing a record of `cellnet trace --record`.
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <iostream>

#include "cellnet/ipc/names.hpp"
#include "cellnet/plugin_host/own_library.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "web_live_cell.hpp"
#include "web_replay.hpp"
#include "web_server.hpp"
#include "web_token.hpp"

namespace cellnet::cli {
namespace {

/// One frame of the feed: events are coalesced this long (the page keeps up however fast the cell fires).
constexpr auto FRAME_PERIOD = std::chrono::milliseconds(50);

/// The page's folder: share/cellnet/web beside the program's bin/ (the build tree and the install tree alike).
std::filesystem::path page_folder() {
  const std::filesystem::path program = plugin::this_program();
  if (program.empty()) return {};
  return program.parent_path().parent_path() / "share" / "cellnet" / "web";
}

class WebCommand final : public Command {
 public:
  CLI::App* add(CLI::App& app) override {
    auto* sub = app.add_subcommand(
        "web",
        "Serve the live page of a running cell: its net with the marking, the timeline, the event log and "
        "the "
        "operator actions, in a browser (exit 5 if none runs); or, with --replay, the page playing a record");
    sub->add_option("CELL", cell_, "cell name");
    sub->add_option(
        "--replay", replay_,
        "serve the page over RECORD (of `cellnet trace --record`) instead of a running cell: a time "
        "slider, play/pause and speed");
    sub->add_option("--port", options_.port, "TCP port of the page and its WebSocket (0: any free port)")
        ->capture_default_str();
    sub->add_option("--bind", options_.bind,
                    "address to listen on; any but a loopback address needs a token (given, or generated and printed)")
        ->capture_default_str();
    sub->add_option("--token", options_.token,
                    "require TOKEN of the page, the WebSocket and every action (401 without it)");
    sub->add_flag("--read-only", read_only_, "show the cell only: no operator actions on the page");
    return sub;
  }

  int run() override {
    if (replay_.empty() == cell_.empty()) {
      std::cerr << "cellnet web: give either CELL or --replay RECORD\n";
      return USAGE;
    }
    if (!replay_.empty()) return run_replay();
    if (ipc::segment_name(cell_).empty()) {
      std::cerr << "cellnet web: '" << cell_ << "' is not a cell name (letters, digits, '_' and '-')\n";
      return USAGE;
    }
    const bool generated = need_token();
    std::signal(SIGPIPE, SIG_IGN);
    WebLiveCell live(cell_, read_only_, options_.token, std::cerr);
    if (int rc = live.attach(); rc != OK) return rc;
    return serve(
        {[&] { return live.snapshot(); },
         [&](const std::string& message, const std::string& client) { return live.answer(message, client); }},
        "cell " + cell_, token_note(generated) + (read_only_ ? "  (read-only)" : ""), [&](WebServer& server) {
          for (const auto& frame : live.tick(server.clients() > 0)) server.broadcast(frame);
        });
  }

 private:
  /// Makes a token when the address is not a loopback one and none was given; true when it did.
  bool need_token() {
    if (!options_.token.empty() || is_loopback_address(options_.bind)) return false;
    options_.token = generate_token();
    return true;
  }

  int run_replay() {
    WebReplay replay;
    std::string error;
    if (!replay.load(replay_, error)) {
      std::cerr << error << "\n";  // FILE:LINE:COL: error: ..., as compilers say it
      return USAGE;
    }
    const bool generated = need_token();
    std::signal(SIGPIPE, SIG_IGN);
    return serve({[&] { return replay.snapshot(); },
                  [&](const std::string& message, const std::string&) { return replay.answer(message); }},
                 "replay of " + replay_,
                 "  (cell " + replay.cell() + ", " + std::to_string(replay.events()) + " events)" +
                     token_note(generated),
                 [](WebServer&) {});
  }

  static std::string token_note(bool generated) {
    return generated ? "  (token generated for this run: it is printed only here)" : "";
  }

  /// Serves the page with `handlers` until interrupted, first printing "web: WHAT at URL NOTES".
  int serve(WebHandlers handlers, const std::string& what, const std::string& notes,
            const std::function<void(WebServer&)>& tick) {
    options_.root = page_folder();
    if (!std::filesystem::is_regular_file(options_.root / "index.html")) {
      std::cerr << "cellnet web: the page is not installed at " << options_.root.string()
                << " (build the target cellnet_web_page)\n";
      return RUNTIME_FAULT;
    }
    WebServer server(options_, std::move(handlers));
    if (auto error = server.listen()) {
      std::cerr << "cellnet web: " << *error << "\n";
      return RUNTIME_FAULT;
    }
    std::string url = "http://" + (options_.bind.find(':') != std::string::npos ? "[" + options_.bind + "]"
                                                                                 : options_.bind) +
                      ":" + std::to_string(server.port()) + "/";
    if (!options_.token.empty()) url += "?token=" + options_.token;
    std::cout << "web: " << what << " at " << url << notes << std::endl;
    server.run(FRAME_PERIOD, [&] { tick(server); });
    std::cerr << "web: stopped\n";
    return OK;
  }

  std::string cell_;
  std::string replay_;
  bool read_only_ = false;
  WebServerOptions options_;
};

}  // namespace

std::unique_ptr<Command> make_web_command() { return std::make_unique<WebCommand>(); }

}  // namespace cellnet::cli
