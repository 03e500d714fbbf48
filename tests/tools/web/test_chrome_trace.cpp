// SPDX-License-Identifier: Apache-2.0
// The Chrome trace writer on decoded events as the tracer hands them over: device samples become counter
// tracks and signal changes instants on a `signals` track, beside the action slices (issue 17, item 5).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "chrome_trace.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

class ChromeTrace : public ::testing::Test {
 protected:
  ChromeTrace() {
    tables_.raw = {{"cell", "c"}};
    tables_.devices = {"arm", "mobile"};
    tables_.clock_origin_ns = 1'000'000;
  }
  /// The trace written for `events`, parsed.
  json written(const std::vector<json>& events) {
    std::ostringstream out;
    ChromeTraceWriter sut(out, tables_);
    for (const auto& e : events) sut.add(e);
    sut.finish(9'000'000);
    return json::parse(out.str());
  }
  NetTables tables_;
};

TEST_F(ChromeTrace, SamplesBecomeCounterTracksNamedByDeviceAndSample) {
  const auto trace = written({
      {{"type", "sample"}, {"time_ns", 2'000'000}, {"device", "arm"}, {"sample", "tool"}, {"values", {100.0, 20.0, 5.0}}},
      {{"type", "sample"}, {"time_ns", 3'000'000}, {"device", "mobile"}, {"sample", "speed"}, {"values", {0.4}}},
  });
  std::vector<json> counters;
  for (const auto& e : trace["traceEvents"]) {
    if (e["ph"] == "C") counters.push_back(e);
  }
  ASSERT_EQ(counters.size(), 2U);
  EXPECT_EQ(counters[0]["name"], "arm.tool");
  EXPECT_DOUBLE_EQ(counters[0]["ts"].get<double>(), 1000.0);  // microseconds after the cell's clock origin
  EXPECT_EQ(counters[0]["args"], (json{{"0", 100.0}, {"1", 20.0}, {"2", 5.0}}));
  EXPECT_EQ(counters[1]["name"], "mobile.speed");
  EXPECT_EQ(counters[1]["args"], (json{{"value", 0.4}}));
}

TEST_F(ChromeTrace, SignalChangesAreInstantsOnASignalsTrackOfTheirOwn) {
  const auto trace = written({
      {{"type", "signal"}, {"time_ns", 4'000'000}, {"signal", "start"}, {"value", true}},
      {{"type", "signal"}, {"time_ns", 5'000'000}, {"signal", "start"}, {"value", false}},
  });
  std::int64_t signals_track = -1;
  std::vector<json> instants;
  for (const auto& e : trace["traceEvents"]) {
    if (e["ph"] == "M" && e["name"] == "thread_name" && e["args"]["name"] == "signals") signals_track = e["tid"];
    if (e["ph"] == "i") instants.push_back(e);
  }
  EXPECT_EQ(signals_track, 3);  // after the net (0) and the two devices
  ASSERT_EQ(instants.size(), 2U);
  EXPECT_EQ(instants[0]["name"], "start=1");
  EXPECT_EQ(instants[0]["tid"], signals_track);
  EXPECT_EQ(instants[0]["cat"], "signal");
  EXPECT_EQ(instants[1]["name"], "start=0");
  EXPECT_EQ(instants[1]["args"]["value"], false);
}

}  // namespace
}  // namespace cellnet::cli
