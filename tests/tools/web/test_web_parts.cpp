// SPDX-License-Identifier: Apache-2.0
// The parts of `cellnet web` a browser cannot see at work: which file a URL names, the token, the bounded
// client queue, the Host and Origin rules, what a replay serves; and `cellnet web` of a cell that does not
// run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "run_command.hpp"
#include "test_paths.hpp"
#include "web_client_queue.hpp"
#include "web_replay.hpp"
#include "web_server.hpp"
#include "web_static_files.hpp"
#include "web_token.hpp"

namespace cellnet::cli {
namespace {

namespace fs = std::filesystem;

/// A page folder with index.html and lib/a.js, beside a secret file outside it.
class WebStaticFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = test::scratch_dir();
    root_ = base_ / "page";
    fs::create_directories(root_ / "lib");
    std::ofstream(root_ / "index.html") << "<html></html>";
    std::ofstream(root_ / "lib" / "a.js") << "1;";
    std::ofstream(base_ / "secret.txt") << "secret";
  }
  fs::path base_;
  fs::path root_;
};

TEST_F(WebStaticFiles, RootNamesIndexHtmlAndAQueryIsIgnored) {
  const auto sut = resolve_static_file(root_, "/?token=abc");
  ASSERT_TRUE(sut);
  EXPECT_EQ(sut->filename(), "index.html");
  const auto script = resolve_static_file(root_, "/lib/a.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->filename(), "a.js");
}

TEST_F(WebStaticFiles, NoPathOutsideTheFolderIsServedWhateverTheUrlEncodes) {
  for (const char* target : {"/../secret.txt", "/lib/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E%2Fsecret.txt",
                             "/lib/..%2f..%2fsecret.txt", "/..\\secret.txt", "/lib%5c..%5c..%5csecret.txt",
                             "//etc/passwd", "/%2fetc%2fpasswd", "/index.html%00.js", "/%zz", "/%2", "relative"}) {
    EXPECT_FALSE(resolve_static_file(root_, target)) << target;
  }
}

TEST_F(WebStaticFiles, ALinkInsideTheFolderThatLeadsOutIsRefused) {
  fs::create_symlink(base_ / "secret.txt", root_ / "leak.txt");
  EXPECT_FALSE(resolve_static_file(root_, "/leak.txt"));
}

TEST_F(WebStaticFiles, AFolderOrAMissingFileIsNothing) {
  EXPECT_FALSE(resolve_static_file(root_, "/lib"));
  EXPECT_FALSE(resolve_static_file(root_, "/missing.js"));
}

TEST(WebStaticFileParts, PercentDecodingAndQueryParameters) {
  EXPECT_EQ(percent_decode("/a%20b%2F"), "/a b/");
  EXPECT_FALSE(percent_decode("%4"));
  EXPECT_FALSE(percent_decode("%00"));
  EXPECT_EQ(query_parameter("/ws?x=1&token=a%2Bb", "token"), "a+b");
  EXPECT_EQ(query_parameter("/ws?tokens=1", "token"), "");
  EXPECT_EQ(query_parameter("/ws", "token"), "");
  EXPECT_EQ(content_type_of("x/app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(content_type_of("x/blob"), "application/octet-stream");
}

TEST(WebToken, EqualOnlyWhenEveryByteAndTheLengthAgree) {
  EXPECT_TRUE(tokens_equal("abc123", "abc123"));
  EXPECT_FALSE(tokens_equal("abc124", "abc123"));
  EXPECT_FALSE(tokens_equal("abc12", "abc123"));
  EXPECT_FALSE(tokens_equal("abc1234", "abc123"));
  EXPECT_FALSE(tokens_equal("", "abc123"));
  EXPECT_FALSE(tokens_equal(std::string_view("abc\0", 4), "abc"));
}

TEST(WebToken, GeneratedTokensAre32HexDigitsAndDiffer) {
  std::set<std::string> seen;
  for (int i = 0; i < 20; ++i) {
    const std::string sut = generate_token();
    ASSERT_EQ(sut.size(), 32U);
    EXPECT_EQ(sut.find_first_not_of("0123456789abcdef"), std::string::npos) << sut;
    seen.insert(sut);
  }
  EXPECT_EQ(seen.size(), 20U);
}

TEST(WebToken, ARequestCarriesItAsBearerQueryOrCookie) {
  EXPECT_EQ(token_of_request("Bearer t1", "/?token=t2", "cellnet_token=t3"), "t1");
  EXPECT_EQ(token_of_request("", "/?token=t2", "cellnet_token=t3"), "t2");
  EXPECT_EQ(token_of_request("", "/", "a=b; cellnet_token=t3; c=d"), "t3");
  EXPECT_EQ(token_of_request("", "/", "xcellnet_token=t3"), "");
  EXPECT_EQ(token_of_request("Basic dXNlcg==", "/", ""), "");
}

TEST(WebToken, OnlyLoopbackAddressesServeWithoutOne) {
  EXPECT_TRUE(is_loopback_address("127.0.0.1"));
  EXPECT_TRUE(is_loopback_address("127.0.0.2"));
  EXPECT_TRUE(is_loopback_address("::1"));
  EXPECT_TRUE(is_loopback_address("localhost"));
  EXPECT_FALSE(is_loopback_address("0.0.0.0"));
  EXPECT_FALSE(is_loopback_address("192.168.1.5"));
  EXPECT_FALSE(is_loopback_address("::"));
}

TEST(WebHostAndOrigin, WithoutATokenOnlyLoopbackHostNamesAreServed) {
  EXPECT_TRUE(host_allowed("127.0.0.1:8080", false));
  EXPECT_TRUE(host_allowed("localhost:8080", false));
  EXPECT_TRUE(host_allowed("[::1]:8080", false));
  EXPECT_FALSE(host_allowed("evil.example:8080", false)) << "a rebound name gets nothing";
  EXPECT_FALSE(host_allowed("", false));
  EXPECT_TRUE(host_allowed("cell-panel.local:8080", true));
}

TEST(WebHostAndOrigin, TheWebSocketOriginMustBeTheServedHost) {
  EXPECT_TRUE(origin_allowed("http://127.0.0.1:8080", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_allowed("http://evil.example", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_allowed("", "127.0.0.1:8080"));
  EXPECT_FALSE(origin_allowed("http://127.0.0.1:8081", "127.0.0.1:8080"));
}

ClientQueue::Frame frame(std::size_t bytes) { return std::make_shared<const std::string>(bytes, 'x'); }

TEST(WebClientQueue, PushFailsAndTheClientIsBehindWhenTheQueueIsFull) {
  ClientQueue sut(3, 1000);
  EXPECT_TRUE(sut.push(frame(10)));
  EXPECT_TRUE(sut.push(frame(10)));
  EXPECT_TRUE(sut.push(frame(10)));
  EXPECT_FALSE(sut.push(frame(10)));
  EXPECT_TRUE(sut.behind());
  EXPECT_TRUE(sut.empty()) << "what it missed is dropped, not held";
  EXPECT_EQ(sut.bytes(), 0U);
  EXPECT_FALSE(sut.push(frame(10))) << "no delta without its base";
  EXPECT_EQ(sut.dropped(), 5U);
  EXPECT_TRUE(sut.wants_snapshot());
}

TEST(WebClientQueue, TheByteBoundHoldsToo) {
  ClientQueue sut(100, 25);
  EXPECT_TRUE(sut.push(frame(10)));
  EXPECT_TRUE(sut.push(frame(10)));
  EXPECT_FALSE(sut.push(frame(10)));
  EXPECT_TRUE(sut.behind());
}

TEST(WebClientQueue, ASnapshotReplacesTheQueueAndEndsBeingBehind) {
  ClientQueue sut(2, 1000);
  sut.push(frame(1));
  sut.push(frame(2));
  sut.push(frame(3));
  ASSERT_TRUE(sut.wants_snapshot());
  sut.push_snapshot(frame(7));
  EXPECT_FALSE(sut.behind());
  EXPECT_FALSE(sut.wants_snapshot());
  ASSERT_FALSE(sut.empty());
  EXPECT_EQ(sut.front()->size(), 7U);
  sut.pop();
  EXPECT_TRUE(sut.empty());
  EXPECT_TRUE(sut.push(frame(1)));
}

TEST(WebCommand, ExitsWith5WhenNoSuchCellRuns) {
  const auto r = test::run_cellnet("web t" + std::to_string(getpid()) + "-no-such-cell --port 0", test::scratch_dir());
  EXPECT_EQ(r.exit_code, 5) << r.out << r.err;
}

TEST(WebCommand, RefusesAName) {
  const auto r = test::run_cellnet("web 'no/such' --port 0", test::scratch_dir());
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
}

TEST(WebCommand, WantsACellOrARecordButNotBoth) {
  EXPECT_EQ(test::run_cellnet("web --port 0", test::scratch_dir()).exit_code, 2);
  const auto both = test::run_cellnet("web somecell --replay run.rec --port 0", test::scratch_dir());
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("either CELL or --replay"), std::string::npos) << both.err;
}

TEST(WebCommand, ReplayOfAFileThatIsNoRecordSaysWhereAndExits2) {
  const auto dir = test::scratch_dir();
  std::ofstream(dir / "notes.txt") << "{\"type\": \"header\", \"format\": \"something-else\"}\n";
  const auto r = test::run_cellnet("web --replay notes.txt --port 0", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("notes.txt:1:1: error: not a cellnet record"), std::string::npos) << r.err;
}

/// A record of a two-place net: one firing of `go`, a command of the arm and its end status.
class WebReplayOfARecord : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (test::scratch_dir() / "run.rec").string();
    const nlohmann::json net = {{"cell", "demo"},
                                {"net", {{"name", "n"}, {"file", "net.yaml"}, {"generation", 0}}},
                                {"places",
                                 {{{"id", "idle"}, {"device", -1}, {"command", ""}, {"initial", 1}},
                                  {{"id", "move"}, {"device", 0}, {"command", "MOVE"}, {"initial", 0}}}},
                                {"transitions", {{{"id", "go"}, {"in", {{0, 1}}}, {"out", {{1, 1}}}}}},
                                {"signals", nlohmann::json::array()},
                                {"devices", {"arm"}},
                                {"clock_origin_ns", 0},
                                {"time_scale", 1.0},
                                {"marking", {0, 1}}};
    std::ofstream out(path_);
    out << nlohmann::json{{"type", "header"}, {"format", "cellnet-record"}, {"version", 1},
                          {"cell", "demo"},   {"from_start", from_start_},  {"net", net}}
               .dump()
        << "\n"
        << R"({"n":0,"t":0.5,"type":"fire","transition":"go","seq":1})"
        << "\n"
        << R"({"n":0,"t":0.5,"type":"marking","marked":{"move":1},"changed":{"idle":0,"move":1}})"
        << "\n"
        << R"({"n":1,"t":0.5,"type":"command","place":"move","seq":1,"device":"arm","command":"MOVE"})"
        << "\n"
        << R"({"type":"lost","count":2,"total":2})"
        << "\n"
        << R"({"n":4,"t":1.5,"type":"status","place":"move","device":"arm","seq":1,"status":"done","message":""})"
        << "\n"
        << R"({"type":"end","reason":"cell stopped"})"
        << "\n";
  }
  std::string path_;
  bool from_start_ = true;
};

TEST_F(WebReplayOfARecord, TheSnapshotCarriesTheNetTheStartMarkingAndEveryEvent) {
  WebReplay sut;
  std::string error;
  ASSERT_TRUE(sut.load(path_, error)) << error;
  EXPECT_EQ(sut.cell(), "demo");
  EXPECT_EQ(sut.events(), 4U);
  const auto frame = nlohmann::json::parse(sut.snapshot());
  EXPECT_EQ(frame["type"], "snapshot");
  EXPECT_EQ(frame["mode"], "replay");
  EXPECT_EQ(frame["read_only"], true);
  EXPECT_EQ(frame["marked"], (nlohmann::json{{"idle", 1}}));  // from the start: the initial marking
  EXPECT_EQ(frame["net"]["devices"][0], "arm");
  EXPECT_EQ(frame["record"]["events"].size(), 4U);
  EXPECT_EQ(frame["record"]["events"][3]["status"], "done");
  EXPECT_EQ(frame["record"]["lost"], 2);
  EXPECT_EQ(frame["record"]["ended"], true);
  EXPECT_EQ(frame["record"]["end_reason"], "cell stopped");
  EXPECT_DOUBLE_EQ(frame["t"].get<double>(), 0.5);
}

TEST_F(WebReplayOfARecord, ARecordJoinedLateStartsAtTheMarkingTheCellAnswered) {
  from_start_ = false;
  SetUp();
  WebReplay sut;
  std::string error;
  ASSERT_TRUE(sut.load(path_, error)) << error;
  EXPECT_EQ(nlohmann::json::parse(sut.snapshot())["marked"], (nlohmann::json{{"move", 1}}));
}

TEST_F(WebReplayOfARecord, EveryActionIsRefusedWithReplay) {
  WebReplay sut;
  std::string error;
  ASSERT_TRUE(sut.load(path_, error)) << error;
  for (const char* message : {R"({"id": 3, "action": "signal", "args": {"name": "start", "value": true}})",
                              R"({"id": 4, "action": "why", "args": {"transition": "go"}})", "not json"}) {
    const auto reply = nlohmann::json::parse(sut.answer(message));
    EXPECT_EQ(reply["type"], "reply");
    EXPECT_EQ(reply["ok"], false) << message;
    EXPECT_EQ(reply["error"]["code"], "replay") << message;
  }
  EXPECT_EQ(nlohmann::json::parse(sut.answer(R"({"id": 3, "action": "ack"})"))["id"], 3);
}

TEST(WebReplay, AHeaderWithoutANetIsAnErrorAtItsLine) {
  const auto path = (test::scratch_dir() / "bare.rec").string();
  std::ofstream(path) << R"({"type":"header","format":"cellnet-record","version":1})"
                      << "\n";
  WebReplay sut;
  std::string error;
  EXPECT_FALSE(sut.load(path, error));
  EXPECT_EQ(error, path + ":1:1: error: the record's header carries no net");
}

}  // namespace
}  // namespace cellnet::cli
