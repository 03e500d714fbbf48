// SPDX-License-Identifier: Apache-2.0
#include <grp.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>

#include "cellnet/ipc/cell_segment.hpp"
#include "cellnet/ipc/names.hpp"
#include "cellnet/ipc/control_socket.hpp"
#include "process_helpers.hpp"

#include <mutex>
#include <vector>

namespace cellnet::ipc {
namespace {

using testing::fork_child;
using testing::unique_segment;
using testing::wait_child;

/// A server on a unique socket with a "status" verb.
class ControlSocket : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = control_socket_path(unique_segment("control"));
    auto started = ControlServer::start(path_);
    ASSERT_TRUE(started.ok()) << started.error().message;
    sut_ = std::move(started).value();
    sut_->register_verb("status", [](const nlohmann::json& args) {
      return nlohmann::json{{"marking", {"p1", "p3"}}, {"echo", args.value("echo", "")}};
    });
    sut_->register_verb("signal", [](const nlohmann::json& args) -> nlohmann::json {
      if (!args.contains("name")) {
        throw ControlError("no_such_signal", "signal needs a name");
      }
      throw std::runtime_error("device arm is offline");
    });
  }

  nlohmann::json raw(std::string_view bytes) {
    auto answer = control_request_raw(path_, bytes);
    EXPECT_TRUE(answer.ok()) << answer.error().message;
    return answer.ok() ? nlohmann::json::parse(answer.value(), nullptr, false) : nlohmann::json();
  }

  std::string path_;
  std::unique_ptr<ControlServer> sut_;
};

TEST_F(ControlSocket, RegisteredVerbAnswersAClientInAnotherProcess) {
  const pid_t client = fork_child([&] {
    auto answer = control_request(path_, {{"verb", "status"}, {"args", {{"echo", "hi"}}}});
    if (!answer.ok()) {
      return 1;
    }
    return answer.value()["ok"] == true && answer.value()["result"]["echo"] == "hi" &&
                   answer.value()["result"]["marking"][1] == "p3"
               ? 0
               : 2;
  });
  EXPECT_EQ(wait_child(client), 0);
}

TEST_F(ControlSocket, RequestThatIsNotJsonGetsAMalformedRequestAnswer) {
  const auto answer = raw("{\"verb\": \"status\"\n");
  EXPECT_EQ(answer["ok"], false);
  EXPECT_EQ(answer["error"]["code"], "malformed_request");
  EXPECT_EQ(answer["error"]["message"], "the request is not valid JSON");
}

TEST_F(ControlSocket, RequestWithoutAVerbOrWithBadArgsGetsAnErrorAnswer) {
  EXPECT_EQ(raw("[1, 2]\n")["error"]["code"], "malformed_request");
  EXPECT_EQ(raw("{\"args\": {}}\n")["error"]["code"], "malformed_request");
  EXPECT_EQ(raw("{\"verb\": 3}\n")["error"]["code"], "malformed_request");
  EXPECT_EQ(raw("{\"verb\": \"status\", \"args\": 5}\n")["error"]["code"], "malformed_request");
  EXPECT_EQ(raw("\n")["error"]["code"], "malformed_request");
  EXPECT_EQ(raw(std::string("\x00\xff\xfe", 3))["error"]["code"], "malformed_request");
}

TEST_F(ControlSocket, UnknownVerbGetsAnErrorAnswerListingTheKnownVerbs) {
  const auto answer = raw("{\"verb\": \"explode\"}\n");
  EXPECT_EQ(answer["error"]["code"], "unknown_verb");
  EXPECT_NE(answer["error"]["message"].get<std::string>().find("signal, status"), std::string::npos);
}

TEST_F(ControlSocket, OversizedRequestGetsATooLargeAnswer) {
  const std::string huge(max_control_request + 10, ' ');
  EXPECT_EQ(raw(huge)["error"]["code"], "too_large");
}

TEST_F(ControlSocket, HandlerRefusalsAndFailuresBecomeErrorAnswers) {
  EXPECT_EQ(raw("{\"verb\": \"signal\"}")["error"]["code"], "no_such_signal");
  const auto failed = raw("{\"verb\": \"signal\", \"args\": {\"name\": \"x\"}}");
  EXPECT_EQ(failed["error"]["code"], "failed");
  EXPECT_EQ(failed["error"]["message"], "device arm is offline");
}

TEST_F(ControlSocket, ClientThatSendsNothingGetsATimeoutAnswer) {
  sut_.reset();
  auto started = ControlServer::start(path_, 0600, std::chrono::milliseconds(100));
  ASSERT_TRUE(started.ok());
  sut_ = std::move(started).value();
  sut_->register_verb("status", [](const nlohmann::json&) { return nlohmann::json("idle"); });
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path_.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  char buffer[512] = {};
  const ssize_t got = recv(fd, buffer, sizeof buffer - 1, 0);  // the server answers after its timeout
  close(fd);
  ASSERT_GT(got, 0);
  EXPECT_EQ(nlohmann::json::parse(buffer)["error"]["code"], "timeout");
  // and it still serves the next client
  EXPECT_EQ(raw("{\"verb\": \"status\"}")["ok"], true);
}

TEST_F(ControlSocket, SocketHasTheSegmentsMode) {
  struct stat info {};
  ASSERT_EQ(stat(path_.c_str(), &info), 0);
  EXPECT_TRUE(S_ISSOCK(info.st_mode));
  EXPECT_EQ(info.st_mode & 0777, 0600U);
}

TEST_F(ControlSocket, SecondServerOnALiveSocketIsRefused) {
  auto second = ControlServer::start(path_);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, ErrorCode::ALREADY_RUNNING);
}

TEST(ControlClient, NoSocketIsReportedAsNoSuchCell) {
  auto sut = control_request(control_socket_path(unique_segment("absent")), {{"verb", "status"}});
  ASSERT_FALSE(sut.ok());
  EXPECT_EQ(sut.error().code, ErrorCode::NO_SUCH_CELL);
}

TEST(ControlClient, StaleSocketFileWithNobodyListeningIsReportedAsNoSuchCellAndReplacedByANewServer) {
  const std::string path = control_socket_path(unique_segment("stale_socket"));
  {
    const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
    ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
    close(fd);  // the file stays, nobody listens: like a crashed cell
  }
  auto sut = control_request(path, {{"verb", "status"}});
  ASSERT_FALSE(sut.ok());
  EXPECT_EQ(sut.error().code, ErrorCode::NO_SUCH_CELL);
  auto server = ControlServer::start(path);
  ASSERT_TRUE(server.ok()) << server.error().message;
  EXPECT_FALSE(control_request(path, {{"verb", "nothing"}}).value()["ok"].get<bool>());
}

TEST(ControlAccess, RootTheOwnerAndMembersOfTheGroupAreAllowedAndNobodyElse) {
  constexpr unsigned owner = 1000;
  constexpr unsigned group = 2000;
  EXPECT_TRUE(control_peer_allowed(0, 0, {}, owner, std::nullopt));
  EXPECT_TRUE(control_peer_allowed(owner, 5, {}, owner, std::nullopt));
  EXPECT_FALSE(control_peer_allowed(1001, group, {group}, owner, std::nullopt));  // the mode gives the group nothing
  EXPECT_TRUE(control_peer_allowed(1001, group, {}, owner, group));
  EXPECT_TRUE(control_peer_allowed(1001, 7, {3, group}, owner, group));
  EXPECT_FALSE(control_peer_allowed(1001, 7, {3, 4}, owner, group));
}

/// A server whose socket lets everybody connect (0666) or only a group (0660 and a gid), with clients forked as
/// other users: root may become any uid and gid, no passwd entry needed.
class ControlSocketUsers : public ::testing::Test {
 protected:
  // Far above the ids Debian hands out, and different in every test process.
  static constexpr unsigned BASE_ID = 3900000;
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "clients of other users need root to become them (setuid)";
    path_ = control_socket_path(unique_segment("users"));
    other_uid_ = BASE_ID + static_cast<unsigned>(getpid()) % 50000;
    group_ = other_uid_ + 1;
  }
  void serve(ControlAccess access) {
    auto started = ControlServer::start(path_, access);
    ASSERT_TRUE(started.ok()) << started.error().message;
    sut_ = std::move(started).value();
    sut_->register_verb("status", [](const nlohmann::json&) { return nlohmann::json("idle"); });
    sut_->on_refused([this](const std::string& message) {
      const std::lock_guard lock(mutex_);
      refusals_.push_back(message);
    });
  }
  /// Asks for status as uid with the given effective and supplementary groups; the child's exit code says what
  /// came back: 0 answered, 1 permission_denied answer, 2 PERMISSION_DENIED from connect, 3 anything else.
  int status_as(unsigned uid, unsigned gid, std::vector<gid_t> groups) {
    const pid_t child = fork_child([&] {
      if (setgroups(groups.size(), groups.data()) != 0 || setgid(gid) != 0 || setuid(uid) != 0) return 4;
      auto answer = control_request(path_, {{"verb", "status"}});
      if (!answer.ok()) return answer.error().code == ErrorCode::PERMISSION_DENIED ? 2 : 3;
      if (answer.value()["ok"] == true) return 0;
      return answer.value()["error"]["code"] == "permission_denied" ? 1 : 3;
    });
    return wait_child(child);
  }
  std::vector<std::string> refusals() {
    const std::lock_guard lock(mutex_);
    return refusals_;
  }

  std::string path_;
  unsigned other_uid_ = 0;
  unsigned group_ = 0;
  std::mutex mutex_;
  std::vector<std::string> refusals_;
  std::unique_ptr<ControlServer> sut_;  // last: its thread, which records refusals, stops first
};

TEST_F(ControlSocketUsers, ClientOfAnotherUserIsRefusedAndReportedEvenWhenTheModeLetsItConnect) {
  serve(ControlAccess{0666});
  EXPECT_EQ(status_as(other_uid_, group_, {}), 1);
  const auto told = refusals();
  ASSERT_EQ(told.size(), 1U);
  EXPECT_NE(told[0].find("refused a client of user uid " + std::to_string(other_uid_)), std::string::npos)
      << told[0];
  EXPECT_EQ(told[0].rfind(path_ + ": ", 0), 0U) << told[0];
  EXPECT_EQ(status_as(0, 0, {}), 0);  // root still is
  EXPECT_EQ(refusals().size(), 1U);
}

TEST_F(ControlSocketUsers, ControlGroupOwnsTheSocketAndLetsItsMembersInButNoOneElse) {
  serve(ControlAccess{0660, group_});
  struct stat info {};
  ASSERT_EQ(stat(path_.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0660U);
  EXPECT_EQ(info.st_gid, group_);
  EXPECT_EQ(status_as(other_uid_, group_, {}), 0);                        // the group is its own
  EXPECT_EQ(status_as(other_uid_ + 2, 100, {100, group_}), 0);           // a supplementary member
  EXPECT_EQ(status_as(other_uid_ + 3, 100, {100}), 2);                    // the kernel keeps it out
  EXPECT_TRUE(refusals().empty());  // the kernel refused, the server never saw it
}

}  // namespace
}  // namespace cellnet::ipc
