// SPDX-License-Identifier: Apache-2.0
#include "cellnet/ipc/control_socket.hpp"

#include <poll.h>
#include <pwd.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "errno_text.hpp"

namespace cellnet::ipc {
namespace {

using Clock = std::chrono::steady_clock;

using detail::errno_text;

bool make_address(const std::string& path, sockaddr_un& address) {
  std::memset(&address, 0, sizeof address);
  address.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof address.sun_path) {
    return false;
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return true;
}

int remaining_ms(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(left);
}

/// Connects to path; NO_SUCH_CELL when nobody is there.
Result<int> connect_to(const std::string& path) {
  sockaddr_un address{};
  if (!make_address(path, address)) {
    return Error{ErrorCode::INVALID_ARGUMENT, "control socket path too long: " + path};
  }
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    return Error{ErrorCode::SYSTEM, errno_text("socket", errno)};
  }
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == ENOENT || error == ECONNREFUSED || error == ENOTDIR) {
      return Error{ErrorCode::NO_SUCH_CELL, "no running cell at " + path + " (" + std::strerror(error) + ")"};
    }
    if (error == EACCES) {
      return Error{ErrorCode::PERMISSION_DENIED,
                   "permission denied on " + path +
                       ": only root, the cell's user and the members of its control_group may use it"};
    }
    return Error{ErrorCode::SYSTEM, errno_text("cannot connect to " + path, error)};
  }
  return fd;
}

/// Writes everything or fails.
bool write_all(int fd, std::string_view bytes, Clock::time_point deadline) {
  while (!bytes.empty()) {
    const ssize_t written = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (written > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(written));
      continue;
    }
    if (written < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd waiting{fd, POLLOUT, 0};
      if (::poll(&waiting, 1, remaining_ms(deadline)) <= 0) {
        return false;
      }
      continue;
    }
    return false;
  }
  return true;
}

enum class ReadOutcome { COMPLETE, TOO_LARGE, TIMEOUT, ERROR };

/// Reads until a newline or end of stream, at most limit bytes.
ReadOutcome read_message(int fd, std::string& text, std::size_t limit, Clock::time_point deadline) {
  char buffer[4096];
  for (;;) {
    pollfd waiting{fd, POLLIN, 0};
    const int ready = ::poll(&waiting, 1, remaining_ms(deadline));
    if (ready == 0) {
      return ReadOutcome::TIMEOUT;
    }
    if (ready < 0) {
      if (errno == EINTR) {
        continue;
      }
      return ReadOutcome::ERROR;
    }
    const ssize_t got = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (got == 0) {
      return ReadOutcome::COMPLETE;
    }
    if (got < 0) {
      if (errno == EAGAIN || errno == EINTR) {
        continue;
      }
      return ReadOutcome::ERROR;
    }
    const std::string_view chunk(buffer, static_cast<std::size_t>(got));
    const std::size_t newline = chunk.find('\n');
    text.append(chunk.substr(0, newline));
    if (text.size() > limit) {
      return ReadOutcome::TOO_LARGE;
    }
    if (newline != std::string_view::npos) {
      return ReadOutcome::COMPLETE;
    }
  }
}

/// The supplementary groups of the peer on fd (empty when the kernel cannot say).
std::vector<unsigned> peer_groups(int fd) {
  std::vector<gid_t> groups(64);
  for (int attempt = 0; attempt < 4; ++attempt) {
    auto size = static_cast<socklen_t>(groups.size() * sizeof(gid_t));
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERGROUPS, groups.data(), &size) == 0) {
      groups.resize(size / sizeof(gid_t));
      return {groups.begin(), groups.end()};
    }
    if (errno != ERANGE) break;
    groups.resize(size / sizeof(gid_t) + 1);  // the kernel said how many there are
  }
  return {};
}

/// "name" for a uid, or "uid N" when it has no passwd entry.
std::string user_name(uid_t uid) {
  passwd entry{};
  passwd* found = nullptr;
  char buffer[1024];
  if (::getpwuid_r(uid, &entry, buffer, sizeof buffer, &found) == 0 && found != nullptr) {
    return std::string(found->pw_name);
  }
  return "uid " + std::to_string(uid);
}

}  // namespace

bool control_peer_allowed(unsigned uid, unsigned gid, const std::vector<unsigned>& groups, unsigned owner,
                          std::optional<unsigned> group) {
  if (uid == 0 || uid == owner) return true;
  if (!group) return false;
  return gid == *group || std::find(groups.begin(), groups.end(), *group) != groups.end();
}

nlohmann::json control_error_answer(std::string_view code, std::string_view message) {
  return {{"ok", false}, {"error", {{"code", code}, {"message", message}}}};
}

Result<std::unique_ptr<ControlServer>> ControlServer::start(const std::string& path, ControlAccess access,
                                                            std::chrono::milliseconds request_timeout) {
  sockaddr_un address{};
  if (!make_address(path, address)) {
    return Error{ErrorCode::INVALID_ARGUMENT, "control socket path too long: " + path};
  }
  struct stat existing {};
  if (::lstat(path.c_str(), &existing) == 0) {
    if (!S_ISSOCK(existing.st_mode)) {
      return Error{ErrorCode::INVALID_ARGUMENT, path + " exists and is not a socket"};
    }
    auto probe = connect_to(path);
    if (probe.ok()) {
      ::close(probe.value());
      return Error{ErrorCode::ALREADY_RUNNING, "a running cell already serves " + path};
    }
    ::unlink(path.c_str());  // stale: its server died
  }
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    return Error{ErrorCode::SYSTEM, errno_text("socket", errno)};
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    ::close(fd);
    return Error{ErrorCode::SYSTEM, errno_text("cannot bind " + path, error)};
  }
  if (access.group && ::chown(path.c_str(), static_cast<uid_t>(-1), static_cast<gid_t>(*access.group)) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(path.c_str());
    return Error{ErrorCode::SYSTEM,
                 errno_text("cannot give " + path + " to group " + std::to_string(*access.group) +
                                " (the cell's user must be root or a member of it)",
                            error)};
  }
  struct stat bound {};
  if (::chmod(path.c_str(), static_cast<mode_t>(access.mode)) != 0 || ::stat(path.c_str(), &bound) != 0 ||
      ::listen(fd, 64) != 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(path.c_str());
    return Error{ErrorCode::SYSTEM, errno_text("cannot listen on " + path, error)};
  }
  // Connecting needs write permission: the group is let in only when the mode gives it that.
  const std::optional<unsigned> group =
      (access.mode & 0020U) != 0 ? std::optional<unsigned>(bound.st_gid) : std::nullopt;
  const int wake = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake < 0) {
    const int error = errno;
    ::close(fd);
    ::unlink(path.c_str());
    return Error{ErrorCode::SYSTEM, errno_text("eventfd", error)};
  }
  std::unique_ptr<ControlServer> server(new ControlServer(path, fd, wake, request_timeout, group));
  server->thread_ = std::thread([raw = server.get()] { raw->run(); });
  return server;
}

ControlServer::ControlServer(std::string path, int listen_fd, int wake_fd,
                             std::chrono::milliseconds request_timeout, std::optional<unsigned> group)
    : path_(std::move(path)),
      listen_fd_(listen_fd),
      wake_fd_(wake_fd),
      request_timeout_(request_timeout),
      owner_(::geteuid()),
      group_(group) {}

ControlServer::~ControlServer() {
  stop();
  ::close(listen_fd_);
  ::close(wake_fd_);
  ::unlink(path_.c_str());
}

void ControlServer::register_verb(const std::string& verb, ControlHandler handler) {
  const std::lock_guard lock(handlers_mutex_);
  handlers_[verb] = std::move(handler);
}

void ControlServer::on_refused(ControlRefusalHandler handler) {
  const std::lock_guard lock(handlers_mutex_);
  refused_ = std::move(handler);
}

std::string ControlServer::refusal(int fd) {
  ucred peer{};
  socklen_t size = sizeof peer;
  std::string why;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &peer, &size) != 0) {
    why = errno_text("a client whose credentials cannot be read (SO_PEERCRED)", errno);
  } else if (!control_peer_allowed(peer.uid, peer.gid, peer_groups(fd), owner_, group_)) {
    why = "refused a client of user " + user_name(peer.uid) + " (uid " + std::to_string(peer.uid) + ", pid " +
          std::to_string(peer.pid) + "): not root, not the cell's user (uid " + std::to_string(owner_) + ")" +
          (group_ ? ", not in the control group (gid " + std::to_string(*group_) + ")" : std::string());
  } else {
    return {};
  }
  ControlRefusalHandler told;
  {
    const std::lock_guard lock(handlers_mutex_);
    told = refused_;
  }
  if (told) told(path_ + ": " + why);
  return why;
}

void ControlServer::stop() noexcept {
  if (thread_.joinable()) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t written = ::write(wake_fd_, &one, sizeof one);
    thread_.join();
  }
}

void ControlServer::run() {
  for (;;) {
    pollfd waiting[2] = {{listen_fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    if (::poll(waiting, 2, -1) < 0) {
      if (errno == EINTR) {
        continue;
      }
      return;
    }
    if ((waiting[1].revents & POLLIN) != 0) {
      return;
    }
    if ((waiting[0].revents & POLLIN) != 0) {
      const int connection = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
      if (connection >= 0) {
        serve_connection(connection);
        ::close(connection);
      }
    }
  }
}

void ControlServer::serve_connection(int fd) {
  const auto deadline = Clock::now() + request_timeout_;
  const std::string refused = refusal(fd);
  std::string text;
  nlohmann::json reply;
  // A refused client's request is read too (closing on unread bytes would reset the connection before it reads
  // the answer), but never reaches a handler.
  switch (read_message(fd, text, max_control_request, deadline)) {
    case ReadOutcome::COMPLETE:
      reply = refused.empty() ? answer(text) : control_error_answer("permission_denied", refused);
      break;
    case ReadOutcome::TOO_LARGE:
      reply = control_error_answer("too_large",
                                   "request longer than " + std::to_string(max_control_request) + " bytes");
      break;
    case ReadOutcome::TIMEOUT:
      reply = control_error_answer(
          "timeout", "no complete request within " + std::to_string(request_timeout_.count()) + " ms");
      break;
    case ReadOutcome::ERROR:
      return;
  }
  answered_.fetch_add(1);
  write_all(fd, reply.dump() + "\n", Clock::now() + request_timeout_);
}

nlohmann::json ControlServer::answer(std::string_view request_text) {
  const nlohmann::json request = nlohmann::json::parse(request_text, nullptr, false);
  if (request.is_discarded()) {
    return control_error_answer("malformed_request", "the request is not valid JSON");
  }
  if (!request.is_object()) {
    return control_error_answer("malformed_request", "the request must be a JSON object");
  }
  const auto verb = request.find("verb");
  if (verb == request.end() || !verb->is_string()) {
    return control_error_answer("malformed_request", "the request needs a string member \"verb\"");
  }
  nlohmann::json args = nlohmann::json::object();
  if (const auto found = request.find("args"); found != request.end()) {
    if (!found->is_object()) {
      return control_error_answer("malformed_request", "\"args\" must be a JSON object");
    }
    args = *found;
  }
  ControlHandler handler;
  std::string known;
  {
    const std::lock_guard lock(handlers_mutex_);
    if (const auto found = handlers_.find(verb->get<std::string>()); found != handlers_.end()) {
      handler = found->second;
    } else {
      for (const auto& [name, unused] : handlers_) {
        known += (known.empty() ? "" : ", ") + name;
      }
    }
  }
  if (!handler) {
    return control_error_answer("unknown_verb",
                                "unknown verb \"" + verb->get<std::string>() + "\"" +
                                    (known.empty() ? std::string() : " (known: " + known + ")"));
  }
  try {
    return {{"ok", true}, {"result", handler(args)}};
  } catch (const ControlError& error) {
    return control_error_answer(error.code(), error.what());
  } catch (const std::exception& error) {
    return control_error_answer("failed", error.what());
  } catch (...) {
    return control_error_answer("failed", "the handler of \"" + verb->get<std::string>() + "\" failed");
  }
}

Result<std::string> control_request_raw(const std::string& path, std::string_view bytes,
                                        std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  auto connected = connect_to(path);
  if (!connected.ok()) {
    return connected.error();
  }
  const int fd = connected.value();
  if (!write_all(fd, bytes, deadline)) {
    ::close(fd);
    return Error{ErrorCode::SYSTEM, errno_text("cannot send the request to " + path, errno)};
  }
  ::shutdown(fd, SHUT_WR);
  std::string text;
  const ReadOutcome outcome = read_message(fd, text, 16 * max_control_request, deadline);
  ::close(fd);
  switch (outcome) {
    case ReadOutcome::COMPLETE:
      return text;
    case ReadOutcome::TIMEOUT:
      return Error{ErrorCode::TIMEOUT,
                   "no answer from " + path + " within " + std::to_string(timeout.count()) + " ms"};
    case ReadOutcome::TOO_LARGE:
      return Error{ErrorCode::PROTOCOL, "answer from " + path + " is too large"};
    case ReadOutcome::ERROR:
      break;
  }
  return Error{ErrorCode::SYSTEM, errno_text("cannot read the answer from " + path, errno)};
}

Result<nlohmann::json> control_request(const std::string& path, const nlohmann::json& request,
                                       std::chrono::milliseconds timeout) {
  auto raw = control_request_raw(path, request.dump() + "\n", timeout);
  if (!raw.ok()) {
    return raw.error();
  }
  nlohmann::json answer = nlohmann::json::parse(raw.value(), nullptr, false);
  if (answer.is_discarded() || !answer.is_object() || !answer.contains("ok")) {
    return Error{ErrorCode::PROTOCOL, "the answer from " + path + " is not a cellnet control answer"};
  }
  return answer;
}

}  // namespace cellnet::ipc
