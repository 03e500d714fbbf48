// SPDX-License-Identifier: Apache-2.0
// A sample's values past its third: the SAMPLE_VALUES events the trace writes before a SAMPLE event, put together
// by the decoder
// (the live page draws a detection at its measured size, a map row's runs), and never from two samples.
#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "cellnet/ipc/layout.hpp"
#include "cellnet/runtime/trace_events.hpp"
#include "trace/cell_trace.hpp"
#include "trace_decoder.hpp"

namespace cellnet::cli {
namespace {

using nlohmann::json;

/// The events the supervisor's trace writes for sample `id` of device 1, read back from a real ring.
std::vector<ipc::TraceEvent> sample_events(std::uint32_t id, const std::vector<double>& values) {
  auto ring = std::make_unique<ipc::CellTraceRing>();
  runtime::detail::CellTrace trace(ring.get(), "test");
  trace.sample(id, 0, 1, values);
  ipc::CellTraceReader reader(*ring, ipc::CellTraceReader::Start::BEGINNING);
  std::vector<ipc::TraceEvent> out;
  for (ipc::TraceEvent e; reader.try_read(e) == ipc::TraceReadStatus::OK;) out.push_back(e);
  return out;
}

class TraceSampleValues : public ::testing::Test {
 protected:
  TraceSampleValues() {
    tables_.devices = {"vision", "mobile"};
    tables_.samples = {"detection", "map_row"};
  }
  /// Every object the decoder makes of `events`.
  std::vector<json> decode(const std::vector<ipc::TraceEvent>& events) {
    std::vector<json> out;
    for (const auto& e : events) {
      for (auto& j : decoder_.decode(e, n_++)) out.push_back(std::move(j));
    }
    return out;
  }
  NetTables tables_;
  TraceDecoder decoder_{tables_, {}};
  std::uint64_t n_ = 0;
};

TEST_F(TraceSampleValues, ASampleOfFiveValuesKeepsAllFiveAndItsMoreValuesMakeNoObjectOfTheirOwn) {
  const auto objects = decode(sample_events(0, {120.5, 80.25, 33, 60.1, 29.9}));
  ASSERT_EQ(objects.size(), 1U);
  EXPECT_EQ(objects[0]["type"], "sample");
  EXPECT_EQ(objects[0]["device"], "mobile");
  EXPECT_EQ(objects[0]["sample"], "detection");
  EXPECT_EQ(objects[0]["values"], json::array({120.5, 80.25, 33, 60.1, 29.9}));
  EXPECT_EQ(objects[0]["count"], 5);
}

TEST_F(TraceSampleValues, SixtyFourValuesComeWholeAndThreeOrFewerNeedNoMoreEvents) {
  std::vector<double> row(64);
  for (std::size_t i = 0; i < row.size(); ++i) row[i] = static_cast<double>(i) * 1.5;
  const auto events = sample_events(1, row);
  EXPECT_EQ(events.size(), 1U + 16U);  // 61 values past the third, four an event
  const auto whole = decode(events);
  ASSERT_EQ(whole.size(), 1U);
  EXPECT_EQ(whole[0]["values"].get<std::vector<double>>(), row);
  EXPECT_EQ(sample_events(1, {1, 2, 3}).size(), 1U);
  EXPECT_EQ(decode(sample_events(1, {1, 2, 3}))[0]["values"], json::array({1, 2, 3}));
}

TEST_F(TraceSampleValues, ALostPartKeepsOnlyTheFirstThreeAndIsNeverTakenFromAnotherSample) {
  // The middle one of a sample's more-values events lost (the tracer fell behind): only its own first three.
  auto events = sample_events(1, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
  ASSERT_EQ(events.size(), 4U);
  events.erase(events.begin() + 1);
  auto objects = decode(events);
  ASSERT_EQ(objects.size(), 1U);
  EXPECT_EQ(objects[0]["values"], json::array({0, 1, 2}));
  EXPECT_EQ(objects[0]["count"], 12);
  // Another sample's more values, then this one's SAMPLE without its own (lost): not put together.
  auto other = sample_events(0, {9, 9, 9, 9, 9});
  auto mine = sample_events(1, {1, 2, 3, 4, 5});
  objects = decode({other[0], mine[1]});
  ASSERT_EQ(objects.size(), 1U);
  EXPECT_EQ(objects[0]["values"], json::array({1, 2, 3}));
  // And a complete one after it comes whole again.
  objects = decode(sample_events(0, {5, 6, 7, 8}));
  EXPECT_EQ(objects[0]["values"], json::array({5, 6, 7, 8}));
}

}  // namespace
}  // namespace cellnet::cli
