// SPDX-License-Identifier: Apache-2.0
// Cell configurations: every field, paths relative to the file, --set overrides, and precise errors.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "cellnet/runtime/cell_config.hpp"

namespace cellnet::runtime {
namespace {

const char* const CELL = R"(cell: carrying
net: ../nets/carrying.yaml
plugin_dirs: [../build/lib]
devices:
  - {name: vision, plugin: vision, params: {camera: sim}}
  - {name: mobile, plugin: plugins/libcellnet_mobile.so, mode: process, backend: sim}
limits: {heartbeat_s: 0.2}
journal: carrying.journal
segment: {mode: "0660"}
autostart: true
world: {parts: 3, time_scale: 20}
)";

TEST(CellConfig, EveryFieldIsReadWithPathsRelativeToTheFile) {
  auto sut = parse_cell_config(CELL, "configs/carrying.yaml");
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  const CellConfig& c = *sut.config;
  EXPECT_EQ(c.cell, "carrying");
  EXPECT_EQ(c.net, "nets/carrying.yaml");
  EXPECT_EQ(c.plugin_dirs, std::vector<std::string>{"build/lib"});
  ASSERT_EQ(c.devices.size(), 2U);
  EXPECT_EQ(c.devices[0].params.at("camera"), "sim");
  EXPECT_EQ(c.devices[1].mode, DeviceMode::PROCESS);
  EXPECT_EQ(c.devices[1].plugin, "plugins/libcellnet_mobile.so");
  EXPECT_DOUBLE_EQ(c.limits.heartbeat_s, 0.2);
  EXPECT_EQ(c.journal, "configs/carrying.journal");
  EXPECT_EQ(c.segment_mode, "0660");
  EXPECT_TRUE(c.autostart);
  EXPECT_EQ(c.world.at("parts"), "3");
  EXPECT_DOUBLE_EQ(c.time_scale, 20);
}

TEST(CellConfig, JournalSyncIsEveryRecordUnlessBatched) {
  auto every = parse_cell_config(CELL, "c.yaml");
  ASSERT_TRUE(every.ok()) << every.diagnostics.to_string();
  EXPECT_TRUE(every.config->journal_sync.every);
  auto batch =
      parse_cell_config(std::string(CELL) + "journal_sync: {batch_records: 10, batch_ms: 20}\n", "c.yaml");
  ASSERT_TRUE(batch.ok()) << batch.diagnostics.to_string();
  EXPECT_FALSE(batch.config->journal_sync.every);
  EXPECT_EQ(batch.config->journal_sync.batch_records, 10U);
  EXPECT_DOUBLE_EQ(batch.config->journal_sync.batch_ms, 20);
  auto wrong = parse_cell_config(std::string(CELL) + "journal_sync: sometimes\n", "c.yaml");
  EXPECT_EQ(wrong.diagnostics.to_string(),
            "c.yaml:12:15: unknown journal_sync 'sometimes' (expected every, batch, or {batch_records: N, "
            "batch_ms: M})\n");
}

TEST(CellConfig, TraceRingKeeps4096EventsUnlessTheCellSaysAPowerOfTwoUpTo65536) {
  auto plain = parse_cell_config(CELL, "c.yaml");
  ASSERT_TRUE(plain.ok()) << plain.diagnostics.to_string();
  EXPECT_EQ(plain.config->trace_ring_events, 4096U);
  auto larger = parse_cell_config(std::string(CELL) + "trace: {ring_events: 16384}\n", "c.yaml");
  ASSERT_TRUE(larger.ok()) << larger.diagnostics.to_string();
  EXPECT_EQ(larger.config->trace_ring_events, 16384U);
  for (const char* wrong : {"1000", "32", "131072", "many"}) {
    auto refused = parse_cell_config(std::string(CELL) + "trace: {ring_events: " + wrong + "}\n", "c.yaml");
    EXPECT_NE(refused.diagnostics.to_string().find("c.yaml:12:22: `trace.ring_events`"), std::string::npos)
        << wrong << ": " << refused.diagnostics.to_string();
  }
  auto misspelt = parse_cell_config(std::string(CELL) + "trace: {ring: 1024}\n", "c.yaml");
  EXPECT_NE(misspelt.diagnostics.to_string().find("c.yaml:12:"), std::string::npos)
      << misspelt.diagnostics.to_string();
  EXPECT_NE(misspelt.diagnostics.to_string().find("ring"), std::string::npos)
      << misspelt.diagnostics.to_string();
}

TEST(CellConfig, SetOverridesAValueByDottedPath) {
  auto sut = parse_cell_config(CELL, "c.yaml",
                               {"world.parts=5", "devices.vision.mode=process", "limits.heartbeat_s=1"});
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  EXPECT_EQ(sut.config->world.at("parts"), "5");
  EXPECT_EQ(sut.config->devices[0].mode, DeviceMode::PROCESS);
  EXPECT_DOUBLE_EQ(sut.config->limits.heartbeat_s, 1);
}

TEST(CellConfig, SetCanAddAKeyThatTheFileLacks) {
  auto sut = parse_cell_config(CELL, "c.yaml", {"world.seed=9"});
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  EXPECT_EQ(sut.config->world.at("seed"), "9");
}

TEST(CellConfig, SetTakesAParameterKeyThatHoldsDotsWhole) {
  const char* const modbus = R"(cell: lathe
net: net.yaml
devices:
  - {name: lathe, plugin: machine, params: {modbus.port: 1502, map.chuck_close: coil 3}}
)";
  auto sut = parse_cell_config(modbus, "c.yaml",
                               {"devices.lathe.params.modbus.port=1600", "devices.lathe.params.map.chuck_close=coil 4"});
  ASSERT_TRUE(sut.ok()) << sut.diagnostics.to_string();
  EXPECT_EQ(sut.config->devices[0].params,
            (std::map<std::string, std::string>{{"modbus.port", "1600"}, {"map.chuck_close", "coil 4"}}));
  // One the file lacks is added whole too.
  auto added = parse_cell_config(modbus, "c.yaml", {"devices.lathe.params.modbus.host=10.0.0.2"});
  ASSERT_TRUE(added.ok()) << added.diagnostics.to_string();
  EXPECT_EQ(added.config->devices[0].params.at("modbus.host"), "10.0.0.2");
}

TEST(CellConfig, MalformedSetIsRefused) {
  auto sut = parse_cell_config(CELL, "c.yaml", {"parts"});
  EXPECT_EQ(sut.diagnostics.to_string(),
            "command line: --set 'parts': expected KEY=VALUE, e.g. world.parts=5\n");
}

TEST(CellConfig, SetNamingAMissingDeviceIsRefused) {
  auto sut = parse_cell_config(CELL, "c.yaml", {"devices.lidar.mode=process"});
  EXPECT_EQ(sut.diagnostics.to_string(),
            "command line: --set devices.lidar.mode: no entry 'lidar' in the list\n");
}

TEST(CellConfig, OverriddenValueIsValidatedLikeTheFile) {
  auto sut = parse_cell_config(CELL, "c.yaml", {"devices.vision.mode=sideways"});
  EXPECT_NE(sut.diagnostics.to_string().find("unknown mode 'sideways' (expected in_process or process)"),
            std::string::npos)
      << sut.diagnostics.to_string();
}

TEST(CellConfig, MissingCellAndNetAreReported) {
  auto sut = parse_cell_config("devices: []\n", "c.yaml");
  EXPECT_EQ(sut.diagnostics.to_string(),
            "c.yaml:1:1: `cell:` is missing: name the cell (it names the segment and control socket)\n"
            "c.yaml:1:1: `net:` is missing: name the net file the cell runs\n");
}

TEST(CellConfig, UnknownKeyAndBadValuesHaveTheirPositions) {
  auto sut = parse_cell_config(
      "cell: c\nnet: n.yaml\nautostrat: true\nlimits: {heartbeat_s: -1}\n"
      "devices:\n  - {name: a}\n  - {name: a, backend: hardware}\n",
      "c.yaml");
  EXPECT_EQ(sut.diagnostics.to_string(),
            "c.yaml:3:1: unknown key 'autostrat' in cell configuration (did you mean 'autostart'?)\n"
            "c.yaml:7:5: duplicate device name 'a'\n"
            "c.yaml:7:24: unknown backend 'hardware' (expected sim or real)\n"
            "c.yaml:4:23: `limits.heartbeat_s` must be positive\n");
}

}  // namespace
}  // namespace cellnet::runtime
