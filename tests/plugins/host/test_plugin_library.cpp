// SPDX-License-Identifier: Apache-2.0
// Loading real plugin libraries: the checks at the boundary, and a device driven through the C table.
#include "cellnet/plugin_host/plugin_library.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace cellnet::plugin {
namespace {

/// A host that records what the device reports, with a clock the test moves.
struct RecordingHost {
  double clock = 0;
  std::vector<std::pair<std::uint64_t, cellnet_status_kind>> statuses;
  cellnet_host table{};

  RecordingHost() {
    table.context = this;
    table.emit_status = [](void* c, std::uint64_t seq, cellnet_status_kind kind, double, const char*) {
      static_cast<RecordingHost*>(c)->statuses.emplace_back(seq, kind);
    };
    table.emit_signal = [](void*, const char*, double) {};
    table.emit_sample = [](void*, const char*, const double*, std::size_t) {};
    table.read_variable = [](void*, const char*, double*, std::size_t) { return -1; };
    table.write_variable = [](void*, const char*, const double*, std::size_t) { return -1; };
    table.log = [](void*, int, const char*) {};
    table.now = [](void* c) { return static_cast<RecordingHost*>(c)->clock; };
  }
};

const std::string TIMER = std::string(CELLNET_PLUGIN_DIR) + "/libcellnet_timer.so";

TEST(PluginLibrary, TimerPluginLoadsWithItsKind) {
  auto sut = open_plugin(TIMER);
  ASSERT_TRUE(sut.library) << sut.error;
  EXPECT_STREQ(sut.library->api().kind, "timer");
  EXPECT_EQ(sut.library->api().abi_version, CELLNET_DEVICE_ABI_VERSION);
}

TEST(PluginLibrary, LibraryWithoutEntrySymbolIsRefusedByName) {
  const std::string path = std::string(CELLNET_FIXTURE_DIR) + "/libfixture_no_entry.so";
  auto sut = open_plugin(path);
  EXPECT_FALSE(sut.library);
  EXPECT_EQ(sut.error, path + ": no entry symbol 'cellnet_device_entry': not a cellnet device plugin "
                              "(register the device with CELLNET_REGISTER_DEVICE)");
}

TEST(PluginLibrary, OtherAbiVersionIsRefusedWithBothVersions) {
  const std::string path = std::string(CELLNET_FIXTURE_DIR) + "/libfixture_wrong_abi.so";
  auto sut = open_plugin(path);
  EXPECT_FALSE(sut.library);
  EXPECT_NE(sut.error.find("built for device ABI version 2, this cellnet expects version 1"), std::string::npos)
      << sut.error;
}

TEST(PluginLibrary, MissingFileIsRefused) {
  auto sut = open_plugin("/nonexistent/libx.so");
  EXPECT_FALSE(sut.library);
  EXPECT_EQ(sut.error.rfind("/nonexistent/libx.so: cannot load the plugin", 0), 0U);
}

TEST(PluginLibrary, TimerPluginDescribesItsParametersThroughTheAbi) {
  auto sut = open_plugin(TIMER);
  ASSERT_TRUE(sut.library) << sut.error;
  const auto table = sut.library->parameters();
  ASSERT_TRUE(table);
  ASSERT_EQ(table->size(), 1U);
  EXPECT_STREQ((*table)[0].name, "default_interval");
  EXPECT_EQ((*table)[0].type, ParamType::SECONDS);
  EXPECT_STREQ((*table)[0].default_value, "1");
  EXPECT_STRNE((*table)[0].help, "");
}

TEST(PluginLibrary, FamilyAndChoiceDeclarationsCrossTheAbiWhole) {
  auto sut = open_plugin(std::string(CELLNET_PLUGIN_DIR) + "/libcellnet_scripted.so");
  ASSERT_TRUE(sut.library) << sut.error;
  const auto table = sut.library->parameters();
  ASSERT_TRUE(table);
  const auto fail = std::find_if(table->begin(), table->end(), [](const ParamSpec& p) { return p.name == std::string("fail.*"); });
  ASSERT_NE(fail, table->end());
  EXPECT_EQ(fail->type, ParamType::INTEGER);
  EXPECT_EQ(fail->min, 1);
  EXPECT_EQ(fail->default_value, nullptr);
}

TEST(PluginLibrary, PluginBuiltBeforeTheTableLoadsAndIsNotAskedForIt) {
  auto sut = open_plugin(std::string(CELLNET_FIXTURE_DIR) + "/libfixture_older_table.so");
  ASSERT_TRUE(sut.library) << sut.error;
  EXPECT_FALSE(sut.library->parameters());
  EXPECT_TRUE(check_device_params(*sut.library, {{"anything", "goes"}}).empty());
}

TEST(PluginLibrary, MisspeltDeviceParameterIsFoundWithoutCreatingADevice) {
  auto lib = open_plugin(TIMER);
  ASSERT_TRUE(lib.library) << lib.error;
  const auto sut = check_device_params(*lib.library, {{"defualt_interval", "2"}, {"backend", "sim"}});
  ASSERT_EQ(sut.size(), 1U);
  EXPECT_EQ(sut[0].key, "defualt_interval");
  EXPECT_EQ(sut[0].message, "unknown parameter 'defualt_interval' (did you mean 'default_interval'?)");
}

TEST(PluginResolve, NameIsFoundInThePluginDirectories) {
  auto sut = resolve_plugin("timer", "/", {CELLNET_PLUGIN_DIR});
  EXPECT_EQ(sut.error, "");
  EXPECT_EQ(sut.path, TIMER);
}

TEST(PluginResolve, PathOutsideThePluginDirectoriesIsRefused) {
  auto sut = resolve_plugin(std::string(CELLNET_FIXTURE_DIR) + "/libfixture_no_entry.so", "/", {CELLNET_PLUGIN_DIR});
  EXPECT_EQ(sut.path, "");
  EXPECT_NE(sut.error.find("is outside the configured plugin directories"), std::string::npos) << sut.error;
}

TEST(PluginResolve, UnknownNameSaysWhereItLooked) {
  auto sut = resolve_plugin("teleporter", "/", {CELLNET_PLUGIN_DIR});
  EXPECT_NE(sut.error.find("no plugin named 'teleporter'"), std::string::npos);
}

TEST(TimerDevice, WaitEndsDoneAfterTheIntervalOnTheCellClock) {
  auto lib = open_plugin(TIMER);
  ASSERT_TRUE(lib.library) << lib.error;
  const auto& api = lib.library->api();
  RecordingHost host;
  void* sut = api.create(&host.table, "timer");
  ASSERT_NE(sut, nullptr);
  char error[256] = {};
  ASSERT_EQ(api.configure(sut, nullptr, 0, error, sizeof error), CELLNET_OK) << error;
  ASSERT_EQ(api.activate(sut), CELLNET_OK);
  const cellnet_param params[] = {{"interval", "2.5"}};
  const cellnet_command command{7, "wait", "wait", "", "", params, 1};
  ASSERT_EQ(api.take_command(sut, &command), CELLNET_OK);
  host.clock = 2.4;
  api.step(sut, host.clock);
  EXPECT_TRUE(host.statuses.empty());
  std::uint64_t seq = 0;
  EXPECT_EQ(api.last_command(sut, &seq), CELLNET_COMMAND_RUNNING);
  EXPECT_EQ(seq, 7U);
  host.clock = 2.5;
  api.step(sut, host.clock);
  ASSERT_EQ(host.statuses.size(), 1U);
  EXPECT_EQ(host.statuses[0], std::make_pair(std::uint64_t{7}, CELLNET_STATUS_DONE));
  EXPECT_EQ(api.last_command(sut, &seq), CELLNET_COMMAND_DONE);
  api.destroy(sut);
}

TEST(TimerDevice, BadParameterIsRefusedByConfigure) {
  auto lib = open_plugin(TIMER);
  ASSERT_TRUE(lib.library) << lib.error;
  const auto& api = lib.library->api();
  RecordingHost host;
  void* sut = api.create(&host.table, "timer");
  const cellnet_param params[] = {{"default_interval", "soon"}};
  char error[256] = {};
  EXPECT_EQ(api.configure(sut, params, 1, error, sizeof error), CELLNET_ERROR);
  EXPECT_STREQ(error, "parameter 'default_interval' must be a number of seconds >= 0, not 'soon'");
  api.destroy(sut);
}

TEST(TimerDevice, StopEndsTheRunningWaitAsFailed) {
  auto lib = open_plugin(TIMER);
  ASSERT_TRUE(lib.library) << lib.error;
  const auto& api = lib.library->api();
  RecordingHost host;
  void* sut = api.create(&host.table, "timer");
  const cellnet_command command{3, "wait", "wait", "", "", nullptr, 0};
  api.take_command(sut, &command);
  api.stop(sut);
  host.clock = 10;
  api.step(sut, host.clock);
  ASSERT_EQ(host.statuses.size(), 1U);
  EXPECT_EQ(host.statuses[0].second, CELLNET_STATUS_FAILED);
  api.destroy(sut);
}

}  // namespace
}  // namespace cellnet::plugin
