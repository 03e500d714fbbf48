# SPDX-License-Identifier: Apache-2.0
# A running cell: its configuration, the supervisor's parts, the journal, device hosting, split cells, the trace.
# The only core library that uses ipc, the plugin host, processes and sockets.
cellnet_add_core_library(runtime
  SOURCES
    src/config/cell_config.cpp
    src/journal/journal_reader.cpp
    src/journal/journal_writer.cpp
    src/journal/journal_record.cpp
    src/run.cpp
    src/dds_loader.cpp
    src/run_options.cpp
    src/outcome.cpp
    src/cell_statistics.cpp
    src/supervisor/supervisor.cpp
    src/supervisor/cell_assembly.cpp
    src/supervisor/cell_log.cpp
    src/supervisor/command_router.cpp
    src/supervisor/control_verbs.cpp
    src/supervisor/control_access.cpp
    src/supervisor/device_fleet.cpp
    src/supervisor/journal_keeper.cpp
    src/supervisor/reload.cpp
    src/supervisor/part_reload.cpp
    src/supervisor/hot_reload.cpp
    src/supervisor/device_reports.cpp
    src/supervisor/cell_variables.cpp
    src/supervisor/alarm_handling.cpp
    src/supervisor/choices.cpp
    src/supervisor/service_notifier.cpp
    src/supervisor/journal_stream.cpp
    src/supervisor/ros_bridge.cpp
    src/trace/cell_trace.cpp
    src/device/child_process.cpp
    src/device/run_objects.cpp
    src/device/device_host.cpp
    src/device/held_clock.cpp
    src/device/device_main.cpp
    src/split/split_plan.cpp
    src/split/gate_exchange.cpp
    src/split/variable_handover.cpp
    src/split/part.cpp
    src/split/split_segment.cpp
    src/split/split_launcher.cpp
    src/split/fresh_parts.cpp
    src/split/split_reload.cpp
    src/split/lone_part.cpp
  PUBLIC cellnet::engine cellnet::analysis cellnet::net cellnet::base
  PRIVATE cellnet::ipc cellnet::plugin_host yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)

# sd_notify for a cell run as a systemd service (Type=notify, the watchdog), and spdlog's journal sink.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
target_link_libraries(cellnet_runtime PRIVATE PkgConfig::LIBSYSTEMD)

# LTTng-UST tracepoints (provider `cellnet`), on by default where liblttng-ust-dev is installed. The provider is
# compiled into the runtime, so it is never unloaded while a session refers to it.
pkg_check_modules(LTTNG_UST QUIET IMPORTED_TARGET lttng-ust)
option(CELLNET_WITH_LTTNG "Emit LTTng-UST tracepoints for firings, commands and statuses" ${LTTNG_UST_FOUND})
if(CELLNET_WITH_LTTNG)
  if(NOT LTTNG_UST_FOUND)
    message(FATAL_ERROR "CELLNET_WITH_LTTNG is on but lttng-ust was not found (Debian: liblttng-ust-dev)")
  endif()
  # C, and without cellnet_warnings: the project's C++ warning set does not apply to C, and the provider macros
  # are LTTng's code, not ours.
  add_library(cellnet_lttng_probes OBJECT src/trace/lttng/lttng_probes.c)
  target_include_directories(cellnet_lttng_probes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(cellnet_lttng_probes PRIVATE PkgConfig::LTTNG_UST)
  target_sources(cellnet_runtime PRIVATE $<TARGET_OBJECTS:cellnet_lttng_probes>)
  target_compile_definitions(cellnet_runtime PRIVATE CELLNET_WITH_LTTNG)
  target_link_libraries(cellnet_runtime PRIVATE PkgConfig::LTTNG_UST ${CMAKE_DL_LIBS})
endif()
