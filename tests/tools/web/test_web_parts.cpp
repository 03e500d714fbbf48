// SPDX-License-Identifier: Apache-2.0
// The parts of `cellnet web` a browser cannot see at work: which file a URL names, the token, the bounded client
// queue, the Host and Origin rules; and `cellnet web` of a cell that does not run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "run_command.hpp"
#include "test_paths.hpp"
#include "web_client_queue.hpp"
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

}  // namespace
}  // namespace cellnet::cli
