// SPDX-License-Identifier: Apache-2.0
// A cell as a systemd service, tested without systemd: the sd_notify messages on a NOTIFY_SOCKET the test
// listens on (readiness, the watchdog's pings, none while the supervisor is stopped, the stop), the start that
// resumes from a journal or starts fresh, the control group that lets operators use a cell without root (with
// users the test makes), and the unit template checked by systemd-analyze.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "background_cellnet.hpp"
#include "live_cell.hpp"

namespace cellnet::test {
namespace {

using namespace std::chrono_literals;

/// A datagram socket where a service manager would listen for sd_notify messages. A thread of its own reads it
/// all the time, as systemd does: a socket nobody reads fills up (ten datagrams) and sd_notify then waits.
class NotifyListener {
 public:
  NotifyListener() : path_("/tmp/cellnet-notify-" + std::to_string(getpid()) + ".sock") {
    ::unlink(path_.c_str());
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    path_.copy(address.sun_path, sizeof address.sun_path - 1);
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
    if (bound_) reader_ = std::thread([this] { read_all(); });
  }
  ~NotifyListener() {
    stop_ = true;
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) ::close(fd_);
    ::unlink(path_.c_str());
  }
  NotifyListener(const NotifyListener&) = delete;
  NotifyListener& operator=(const NotifyListener&) = delete;

  [[nodiscard]] bool bound() const { return bound_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  /// The next message, or nullopt when none comes within `limit`.
  std::optional<std::string> next(std::chrono::milliseconds limit) {
    std::unique_lock lock(mutex_);
    if (!arrived_.wait_for(lock, limit, [this] { return !messages_.empty(); })) return std::nullopt;
    std::string message = std::move(messages_.front());
    messages_.pop_front();
    return message;
  }
  /// Waits up to `limit` for a message that contains `text`, passing over the others.
  bool wait_for(const std::string& text, std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      const auto message = next(std::max(left, 1ms));
      if (message && message->find(text) != std::string::npos) return true;
    }
    return false;
  }
  /// Forgets every message read so far.
  void drain() {
    std::lock_guard lock(mutex_);
    messages_.clear();
  }

 private:
  void read_all() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) != 1) continue;
      char buffer[4096];
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n < 0) continue;
      std::lock_guard lock(mutex_);
      messages_.emplace_back(buffer, static_cast<std::size_t>(n));
      arrived_.notify_all();
    }
  }

  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<std::string> messages_;
  std::thread reader_;
};

/// A net that waits for an operator's `start` and never gets it: the cell just runs.
std::string write_waiting_cell(const std::filesystem::path& dir, const std::string& extra = {}) {
  write_file(dir, "net.yaml",
             "net: waiting\nplaces:\n  - {id: idle, tokens: 1}\n  - id: busy\n    action: {device: timer, command: wait, "
             "params: {interval: 0.05}}\n  - done\ntransitions:\n  - {id: go, in: [idle], out: [busy], permissive: "
             "[start]}\n  - {id: finish, in: [busy], out: [done]}\n");
  const std::string cell = unique_cell_name();
  write_file(dir, "cell.yaml", "cell: " + cell + "\nnet: net.yaml\ndevices:\n  - {name: timer, plugin: timer}\n" + extra);
  return cell;
}

/// The process's state letter from /proc (T: stopped), or '?' when it cannot be read.
char process_state(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  return close == std::string::npos || close + 2 >= text.size() ? '?' : text[close + 2];
}

/// Sets NOTIFY_SOCKET and WATCHDOG_USEC for the cellnet started while it lives (a child inherits them).
class ServiceEnvironment {
 public:
  ServiceEnvironment(const std::string& socket, const std::string& watchdog_usec) {
    ::setenv("NOTIFY_SOCKET", socket.c_str(), 1);
    ::setenv("WATCHDOG_USEC", watchdog_usec.c_str(), 1);
  }
  ~ServiceEnvironment() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
  }
  ServiceEnvironment(const ServiceEnvironment&) = delete;
  ServiceEnvironment& operator=(const ServiceEnvironment&) = delete;
};

TEST(CliService, ReadyThenWatchdogPingsThenStoppingArriveOnTheNotifySocket) {
  const auto dir = scratch_dir();
  const std::string cell = write_waiting_cell(dir);
  NotifyListener listener;
  ASSERT_TRUE(listener.bound()) << listener.path();
  std::optional<BackgroundCellnet> sut;
  {
    ServiceEnvironment env(listener.path(), "200000");
    sut.emplace(std::vector<std::string>{"run", "cell.yaml"}, dir, "cell");
  }
  const auto ready = listener.next(60s);
  ASSERT_TRUE(ready) << sut->err();
  EXPECT_NE(ready->find("READY=1"), std::string::npos) << *ready;
  EXPECT_NE(ready->find("STATUS=cell '" + cell + "' up, control "), std::string::npos) << *ready;
  // Ready means answering: the live verbs work from the first message on.
  const auto status = run_cellnet("status " + cell, dir);
  EXPECT_EQ(status.exit_code, 0) << status.out << status.err;
  EXPECT_TRUE(listener.wait_for("WATCHDOG=1", 30s));
  EXPECT_TRUE(listener.wait_for("WATCHDOG=1", 30s));
  sut->signal(SIGTERM);
  EXPECT_TRUE(listener.wait_for("STOPPING=1", 60s));
  EXPECT_EQ(sut->wait(), 0) << sut->err();
}

TEST(CliService, SupervisorStoppedWithSigstopSendsNoWatchdogPingsAndResumesThemWhenContinued) {
  const auto dir = scratch_dir();
  write_waiting_cell(dir);
  NotifyListener listener;
  ASSERT_TRUE(listener.bound()) << listener.path();
  std::optional<BackgroundCellnet> sut;
  {
    ServiceEnvironment env(listener.path(), "100000");  // a ping at least every 50 ms while it runs
    sut.emplace(std::vector<std::string>{"run", "cell.yaml"}, dir, "cell");
  }
  ASSERT_TRUE(listener.wait_for("READY=1", 60s)) << sut->err();
  ASSERT_TRUE(listener.wait_for("WATCHDOG=1", 30s));
  sut->signal(SIGSTOP);
  ASSERT_TRUE(eventually([&] { return process_state(sut->pid()) == 'T'; }, 30s));
  // What it sent before it stopped, also what the reader had yet to take from the socket.
  listener.drain();
  std::this_thread::sleep_for(200ms);
  listener.drain();
  // Twenty watchdog intervals: a running loop would have pinged forty times; a hung one (this) sends nothing.
  EXPECT_FALSE(listener.next(2s).has_value());
  sut->signal(SIGCONT);
  EXPECT_TRUE(listener.wait_for("WATCHDOG=1", 30s));
  sut->signal(SIGTERM);
  EXPECT_EQ(sut->wait(), 0) << sut->err();
}

TEST(CliService, WithoutANotifySocketTheCellSendsNothingAndRunsAsBefore) {
  const auto dir = scratch_dir();
  write_waiting_cell(dir);
  NotifyListener listener;  // bound, but nobody names it to the cell
  ASSERT_TRUE(listener.bound());
  BackgroundCellnet sut({"run", "cell.yaml"}, dir, "cell");
  EXPECT_FALSE(listener.next(2s).has_value());
  sut.signal(SIGTERM);
  EXPECT_EQ(sut.wait(), 0) << sut.err();
}

TEST(CliService, ResumeOrFreshStartsFreshWithoutAJournalAndResumesFromOne) {
  const auto dir = scratch_dir();
  write_waiting_cell(dir, "journal: cell.journal\nautostart: true\n");
  const auto fresh = run_cellnet("run cell.yaml --until-idle --resume-or-fresh", dir);
  ASSERT_EQ(fresh.exit_code, 0) << fresh.out << fresh.err;
  EXPECT_EQ(fresh.out.find("resumed from journal"), std::string::npos) << fresh.out;
  EXPECT_NE(fresh.out.find("final marking: done"), std::string::npos) << fresh.out;
  ASSERT_TRUE(std::filesystem::file_size(dir / "cell.journal") > 0);
  const auto resumed = run_cellnet("run cell.yaml --until-idle --resume-or-fresh", dir);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find("resumed from journal"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("final marking: done"), std::string::npos) << resumed.out;
}

TEST(CliService, ResumeOrFreshAndResumeTogetherAreAUsageError) {
  const auto r = run_cellnet("run cell.yaml --resume --resume-or-fresh", scratch_dir());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("excludes"), std::string::npos) << r.err;
}

/// A group and two users of it and not of it, made for one test with groupadd and useradd and removed when it
/// ends, passed or failed. Both users' primary group is `users`: the member is in the group as a supplementary
/// one, as `usermod -aG` makes an operator.
class TestUsers {
 public:
  TestUsers() {
    const std::string id = std::to_string(getpid());
    group_ = "cnt" + id + "g";
    member_ = "cnt" + id + "m";
    outsider_ = "cnt" + id + "o";
    if (::geteuid() != 0 || !std::filesystem::exists("/usr/sbin/useradd") ||
        !std::filesystem::exists("/usr/sbin/groupadd") || !std::filesystem::exists("/usr/bin/setpriv")) {
      why_not_ = "making test users needs root, useradd, groupadd and setpriv";
      return;
    }
    remove();  // what a test killed before its cleanup left, under a reused pid
    made_ = admin("groupadd " + group_) && admin("useradd -M -N -g users -G " + group_ + " -s /usr/sbin/nologin " + member_) &&
            admin("useradd -M -N -g users -s /usr/sbin/nologin " + outsider_);
  }
  ~TestUsers() { remove(); }
  TestUsers(const TestUsers&) = delete;
  TestUsers& operator=(const TestUsers&) = delete;

  /// Empty when the users are there, else why not (for GTEST_SKIP).
  [[nodiscard]] std::string why_not() const { return made_ ? std::string() : why_not_; }
  [[nodiscard]] const std::string& group() const { return group_; }
  [[nodiscard]] const std::string& member() const { return member_; }
  [[nodiscard]] const std::string& outsider() const { return outsider_; }

  /// Runs `cellnet ARGS` as `user` (its own groups, nothing of root's), from /, output captured in dir.
  CommandResult cellnet_as(const std::string& user, const std::string& args, const std::filesystem::path& dir) const {
    const auto out = dir / (user + ".stdout");
    const auto err = dir / (user + ".stderr");
    const std::string command = "cd / && setpriv --reuid=" + user + " --regid=users --init-groups '" +
                                std::string(CELLNET_BINARY_DIR) + "/bin/cellnet' " + args + " >'" + out.string() +
                                "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_all(out), read_all(err)};
  }

 private:
  /// Runs an admin command, again while another process holds the passwd or group file's lock (the machine is
  /// shared), at most 40 times.
  bool admin(const std::string& command) {
    for (int attempt = 0; attempt < 40; ++attempt) {
      const std::string quiet = command + " 2>/tmp/" + group_ + ".err";
      if (std::system(quiet.c_str()) == 0) return true;
      std::this_thread::sleep_for(250ms);
    }
    std::ifstream in("/tmp/" + group_ + ".err");
    why_not_ = "'" + command + "' failed: " + std::string((std::istreambuf_iterator<char>(in)), {});
    return false;
  }
  /// Removes what there is of them (nothing is there the first time: the failures are expected).
  void remove() const {
    for (const auto& user : {member_, outsider_}) {
      [[maybe_unused]] const int gone = std::system(("userdel " + user + " 2>/dev/null").c_str());
    }
    [[maybe_unused]] const int gone = std::system(("groupdel " + group_ + " 2>/dev/null").c_str());
    ::unlink(("/tmp/" + group_ + ".err").c_str());
  }

  std::string group_, member_, outsider_;
  bool made_ = false;
  std::string why_not_;
};

/// Waits up to 120 s for the cell to answer on its control socket (its mode and group are set by then: the
/// socket file appears at bind, with the default mode, a moment before).
bool control_socket_appears(const std::string& cell, const std::filesystem::path& dir) {
  return eventually([&] { return run_cellnet("status " + cell, dir).exit_code == 0; }, 120s);
}

TEST(CliService, ControlGroupMembersUseTheLiveVerbsAndOtherUsersAreKeptOut) {
  const TestUsers users;
  if (!users.why_not().empty()) GTEST_SKIP() << users.why_not();
  const auto dir = scratch_dir();
  const std::string cell = write_waiting_cell(dir, "control_group: " + users.group() + "\n");
  BackgroundCellnet sut({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(control_socket_appears(cell, dir)) << sut.err();
  struct stat info {};
  ASSERT_EQ(::stat(("/dev/shm/cellnet." + cell + ".sock").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0660U);

  const auto status = users.cellnet_as(users.member(), "status " + cell + " --json", dir);
  EXPECT_EQ(status.exit_code, 0) << status.out << status.err;
  EXPECT_NE(status.out.find("\"marking\""), std::string::npos) << status.out;
  const auto signal = users.cellnet_as(users.member(), "signal " + cell + " start=1", dir);
  EXPECT_EQ(signal.exit_code, 0) << signal.out << signal.err;
  EXPECT_TRUE(eventually([&] { return run_cellnet("status " + cell, dir).out.find("done") != std::string::npos; }, 120s));

  const auto refused = users.cellnet_as(users.outsider(), "status " + cell, dir);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("permission denied"), std::string::npos) << refused.err;
  const auto refused_json = users.cellnet_as(users.outsider(), "signal " + cell + " start=0 --json", dir);
  EXPECT_EQ(refused_json.exit_code, 1) << refused_json.err;
  EXPECT_NE(refused_json.out.find("\"permission_denied\""), std::string::npos) << refused_json.out;
  sut.signal(SIGTERM);
  EXPECT_EQ(sut.wait(), 0) << sut.err();
}

TEST(CliService, ClientOfAnotherUserThatTheModeLetsConnectIsRefusedAndLogged) {
  const TestUsers users;
  if (!users.why_not().empty()) GTEST_SKIP() << users.why_not();
  const auto dir = scratch_dir();
  const std::string cell = write_waiting_cell(dir, "segment: {mode: \"0666\"}\n");
  BackgroundCellnet sut({"run", "cell.yaml"}, dir, "cell");
  ASSERT_TRUE(control_socket_appears(cell, dir)) << sut.err();
  const auto refused = users.cellnet_as(users.outsider(), "status " + cell, dir);
  EXPECT_EQ(refused.exit_code, 1) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("refused a client of user " + users.outsider()), std::string::npos) << refused.err;
  EXPECT_TRUE(eventually([&] { return sut.out().find("refused a client of user " + users.outsider()) != std::string::npos; },
                         60s))
      << sut.out();
  EXPECT_EQ(run_cellnet("status " + cell, dir).exit_code, 0);  // its own user still is served
  sut.signal(SIGTERM);
  EXPECT_EQ(sut.wait(), 0) << sut.err();
}

TEST(CliService, UnknownControlGroupIsRefusedAtItsLine) {
  const auto dir = scratch_dir();
  write_waiting_cell(dir, "control_group: no-such-group-cellnet\n");
  const auto r = run_cellnet("run cell.yaml --until-idle", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("cell.yaml:5:16: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no group 'no-such-group-cellnet' on this machine"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cellnet::test
