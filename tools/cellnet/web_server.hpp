// SPDX-License-Identifier: Apache-2.0
#pragma once
// `cellnet web`: one port serving the page's static files over HTTP and the live feed over a WebSocket
// (Boost.Beast), with the token, Host and Origin checks of the security section.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace cellnet::cli {

/// Where and how the server listens.
struct WebServerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8080;  ///< 0: any free port (port() tells which)
  std::string token;          ///< required of every request when not empty
  std::filesystem::path root;  ///< the page's folder: nothing outside it is served
  std::size_t queue_frames = 512;            ///< per client
  std::size_t queue_bytes = 8 * 1024 * 1024;  ///< per client
};

/// What the server asks of its owner; both are called on the server's thread.
struct WebHandlers {
  /// The frame a client gets when it connects and after it fell behind.
  std::function<std::string()> snapshot;
  /// The answer frame to a client's text message; `client` is its address ("127.0.0.1:41234").
  std::function<std::string(const std::string& message, const std::string& client)> answer;
};

/// The HTTP and WebSocket server.
/// @note One thread: run() serves on the calling thread; broadcast() and clients() are for the tick callback
///       (same thread). stop() may be called from any thread.
class WebServer {
 public:
  WebServer(WebServerOptions options, WebHandlers handlers);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// Binds and listens; an error message when it cannot (a bad address, a port in use).
  std::optional<std::string> listen();
  /// The port listened on (after listen()).
  [[nodiscard]] std::uint16_t port() const;
  /// Queues a frame for every connected WebSocket client.
  void broadcast(const std::string& frame);
  /// WebSocket clients connected now.
  [[nodiscard]] std::size_t clients() const;
  /// Serves until stop(), SIGINT or SIGTERM, calling `tick` every `period` (the feed's frame); returns when the
  /// server stopped.
  void run(std::chrono::milliseconds period, const std::function<void()>& tick);
  /// Ends run().
  void stop();

  /// The sessions' shared state, defined in web_server.cpp.
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// True when a request's Host header may be served: any host when a token is required, else a loopback name
/// only (so a page of another site that resolves its name to 127.0.0.1 gets nothing).
bool host_allowed(const std::string& host, bool token_required);

/// True when a WebSocket upgrade's Origin is the page the server served: http://HOST of the request.
bool origin_allowed(const std::string& origin, const std::string& host);

}  // namespace cellnet::cli
