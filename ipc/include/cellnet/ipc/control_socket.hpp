// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file The cell's control socket: a Unix domain socket beside the segment, one JSON request and one JSON
/// answer per connection, verbs looked up in a handler table that later code fills.
///
/// Framing: the client sends one JSON object, at most max_control_request bytes, ended by a newline or by
/// shutting down its sending side; the server answers one JSON object and a newline, then closes.
/// Request: {"verb": "status", "args": {...}}  (args optional, an object).
/// Answer:  {"ok": true, "result": ...}  or  {"ok": false, "error": {"code": "...", "message": "..."}}
/// with code one of malformed_request, unknown_verb, too_large, timeout, failed, permission_denied.
///
/// Who may connect: the file mode lets the kernel refuse most, and the server checks each client's credentials
/// (SO_PEERCRED) again, so a socket whose mode lets others in still answers only root, its own user and the
/// members of its group; the others get permission_denied and are reported to the refusal handler.

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cellnet/ipc/result.hpp"

namespace cellnet::ipc {

/// Longest request the server reads.
inline constexpr std::size_t max_control_request = std::size_t{64} * 1024;

/// A verb's handler: gets the request's args (an object, empty when absent), returns the result.
/// Throwing ControlError answers {"ok": false} with its code and message; any other exception answers
/// "failed".
using ControlHandler = std::function<nlohmann::json(const nlohmann::json& args)>;

/// Thrown by a handler to refuse a request with a code and a message for the user.
class ControlError : public std::runtime_error {
 public:
  /// A refusal; code is a short snake_case word such as "no_such_signal".
  ControlError(std::string code, const std::string& message)
      : std::runtime_error(message), code_(std::move(code)) {}
  /// The code of the refusal.
  [[nodiscard]] const std::string& code() const noexcept { return code_; }

 private:
  std::string code_;
};

/// The error answer the server sends, as a value (for handlers and tests).
nlohmann::json control_error_answer(std::string_view code, std::string_view message);

/// Who may use a control socket: its file mode and, when set, the group that owns it (`control_group:`).
struct ControlAccess {
  /// Just a mode: the socket keeps the group the server's process creates files with.
  ControlAccess(unsigned file_mode = 0600,  // NOLINT(google-explicit-constructor): a mode alone is the common case
                std::optional<unsigned> owning_group = std::nullopt)
      : mode(file_mode), group(owning_group) {}
  unsigned mode;
  std::optional<unsigned> group;  ///< gid the socket file is given (the server's user must be in it, or root)
};

/// Told of each refused client, with a message naming its user, uid and pid.
/// @note Runs on the server's thread; must not block for long.
using ControlRefusalHandler = std::function<void(const std::string& message)>;

/// Whether a peer with these credentials may use a socket owned by `owner` whose group is `group` (none when
/// the mode gives the group nothing): root, the owner, or a member of the group (`gid` is the peer's effective
/// group, `groups` its supplementary ones).
bool control_peer_allowed(unsigned uid, unsigned gid, const std::vector<unsigned>& groups, unsigned owner,
                          std::optional<unsigned> group);

/// Serves a control socket on its own thread.
class ControlServer {
 public:
  /// Binds path with the given access (the segment's mode, or 0660 and a control group), replacing a stale
  /// socket file; refuses when a live server listens there, or when the group cannot be given to the file.
  static Result<std::unique_ptr<ControlServer>> start(
      const std::string& path, ControlAccess access = {},
      std::chrono::milliseconds request_timeout = std::chrono::milliseconds(1000));
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;
  /// Stops serving and removes the socket file.
  ~ControlServer();

  /// Adds or replaces the handler of a verb.
  /// @note Any thread, any time; handlers run on the server's thread, one request at a time.
  void register_verb(const std::string& verb, ControlHandler handler);
  /// Sets who is told of refused clients (nobody by default).
  /// @note Any thread, any time.
  void on_refused(ControlRefusalHandler handler);
  /// Stops the server thread (the destructor calls it).
  /// @note Any thread but the server's own; blocks until the thread ends.
  void stop() noexcept;
  /// Requests answered so far (any outcome).
  [[nodiscard]] std::uint64_t answered() const noexcept { return answered_.load(); }
  /// The socket path.
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

  /// Answers one request text as the server would (without a socket).
  /// @note Any thread; calls the handler.
  nlohmann::json answer(std::string_view request_text);

 private:
  ControlServer(std::string path, int listen_fd, int wake_fd, std::chrono::milliseconds request_timeout,
                std::optional<unsigned> group);
  void run();
  void serve_connection(int fd);
  /// Empty when the client on fd may be served, else why not (also sent to the refusal handler).
  std::string refusal(int fd);

  std::string path_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;
  std::chrono::milliseconds request_timeout_;
  unsigned owner_;                 ///< the server's effective uid, the socket file's owner
  std::optional<unsigned> group_;  ///< the socket file's group when its mode lets the group in
  std::mutex handlers_mutex_;
  std::map<std::string, ControlHandler, std::less<>> handlers_;
  ControlRefusalHandler refused_;
  std::atomic<std::uint64_t> answered_{0};
  std::thread thread_;
};

/// Sends one request to the control socket at path and returns the answer object (which may be an error
/// answer). Errors: NO_SUCH_CELL when no socket is there or nobody listens (the CLI's exit code 5), TIMEOUT,
/// PROTOCOL when the answer is not JSON, SYSTEM otherwise.
/// @note Any thread; blocks up to timeout.
Result<nlohmann::json> control_request(const std::string& path, const nlohmann::json& request,
                                       std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

/// Sends raw bytes (for tests of malformed requests) and returns the raw answer text.
/// @note Any thread; blocks up to timeout.
Result<std::string> control_request_raw(const std::string& path, std::string_view bytes,
                                        std::chrono::milliseconds timeout = std::chrono::milliseconds(2000));

}  // namespace cellnet::ipc
