// SPDX-License-Identifier: Apache-2.0
// The control relay of a split cell started part by part: a request over DDS gets its answer from the other
// part's serve, a part not up is refused at once, one that does not answer in time is a timeout.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "cellnet/ipc/dds_control_relay.hpp"

namespace cellnet::ipc {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

/// A domain of its own for each test process (loopback only, the default configuration).
DdsSettings test_settings() {
  DdsSettings settings;
  settings.domain = 1 + static_cast<std::uint32_t>(getpid() % 200);
  return settings;
}

/// Asks until the request got through (discovery takes a moment), at most `tries` times.
Result<json> ask_until_matched(DdsControlRelay& relay, std::size_t to, const json& request, int tries = 300) {
  Result<json> answer = Error{ErrorCode::NO_SUCH_CELL, "never asked"};
  for (int i = 0; i < tries; ++i) {
    answer = relay.request(to, request, 10s);
    if (answer || answer.error().code != ErrorCode::NO_SUCH_CELL) return answer;
    std::this_thread::sleep_for(20ms);
  }
  return answer;
}

TEST(DdsControlRelay, ARequestGetsTheOtherPartsAnswerAndAPartNotUpIsRefusedAtOnce) {
  const std::string cell = "relay" + std::to_string(getpid());
  const std::vector<std::string> controllers{"left", "right", "absent"};
  auto left =
      DdsControlRelay::open(cell, controllers, 0, test_settings(), [](const json&) { return json(); });
  ASSERT_TRUE(left) << left.error().message;
  std::atomic<int> served{0};
  auto right = DdsControlRelay::open(cell, controllers, 1, test_settings(), [&served](const json& request) {
    ++served;
    return json{{"ok", true}, {"result", {{"echo", request["args"]}}}};
  });
  ASSERT_TRUE(right) << right.error().message;
  const auto answer =
      ask_until_matched(*left.value(), 1, {{"verb", "split_reload"}, {"args", {{"phase", "census"}}}});
  ASSERT_TRUE(answer) << answer.error().message;
  EXPECT_EQ(answer.value()["result"]["echo"]["phase"], "census") << answer.value().dump();
  // Several in turn, each with its own answer.
  for (int i = 0; i < 5; ++i) {
    const auto again = left.value()->request(1, {{"verb", "v"}, {"args", {{"n", i}}}}, 10s);
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_EQ(again.value()["result"]["echo"]["n"], i);
  }
  EXPECT_EQ(served.load(), 6);
  const auto absent = left.value()->request(2, {{"verb", "v"}}, 10s);
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().code, ErrorCode::NO_SUCH_CELL);
  EXPECT_NE(absent.error().message.find("controller absent is not reachable over DDS"), std::string::npos)
      << absent.error().message;
}

TEST(DdsControlRelay, APartThatDoesNotAnswerInTimeIsATimeoutAndItsLateAnswerIsDropped) {
  const std::string cell = "relayslow" + std::to_string(getpid());
  const std::vector<std::string> controllers{"left", "right"};
  auto left =
      DdsControlRelay::open(cell, controllers, 0, test_settings(), [](const json&) { return json(); });
  ASSERT_TRUE(left) << left.error().message;
  std::atomic<bool> slow{false};
  auto right = DdsControlRelay::open(cell, controllers, 1, test_settings(), [&slow](const json& request) {
    if (slow.load()) std::this_thread::sleep_for(1500ms);
    return json{{"ok", true}, {"result", request["args"]}};
  });
  ASSERT_TRUE(right) << right.error().message;
  ASSERT_TRUE(ask_until_matched(*left.value(), 1, {{"verb", "v"}, {"args", 0}}));
  slow = true;
  const auto late = left.value()->request(1, {{"verb", "v"}, {"args", 1}}, 200ms);
  ASSERT_FALSE(late);
  EXPECT_EQ(late.error().code, ErrorCode::TIMEOUT);
  EXPECT_NE(late.error().message.find("controller right did not answer over DDS"), std::string::npos)
      << late.error().message;
  slow = false;
  // The next request gets its own answer, not the late one of the request that timed out.
  const auto next = left.value()->request(1, {{"verb", "v"}, {"args", 2}}, 10s);
  ASSERT_TRUE(next) << next.error().message;
  EXPECT_EQ(next.value()["result"], 2);
}

}  // namespace
}  // namespace cellnet::ipc
