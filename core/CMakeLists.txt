add_library(cellnet_core
  src/diagnostic.cpp
  src/net.cpp
  src/gate.cpp
  src/yaml_net_reader.cpp
  src/net_validator.cpp
  src/net_loader.cpp
  src/compiled_net.cpp
  src/engine.cpp
  src/engine_state.cpp
  src/journal_record.cpp
  src/journal_writer.cpp
  src/journal_reader.cpp
  src/yaml_net_writer.cpp
  src/dot_writer.cpp
  src/table_writer.cpp
  src/sim_script.cpp
  src/simulator.cpp
  src/replay.cpp
  src/cell_config.cpp
  src/xml_reader.cpp
  src/pnml_reader.cpp
  src/pnml_writer.cpp
  src/state_space.cpp
  src/structural_analysis.cpp
  src/analysis.cpp
  src/analysis_report.cpp
  src/hot_reload.cpp
  src/decomposition.cpp
  src/composition.cpp
  src/equivalence.cpp
)
add_library(cellnet::core ALIAS cellnet_core)
target_include_directories(cellnet_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cellnet_core PRIVATE yaml-cpp nlohmann_json::nlohmann_json $<BUILD_INTERFACE:cellnet_warnings>)
set_target_properties(cellnet_core PROPERTIES OUTPUT_NAME cellnet_core)
set_target_properties(cellnet_core PROPERTIES EXPORT_NAME core)
install(TARGETS cellnet_core EXPORT cellnetTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The runtime: the supervisor and the device hosts, on top of the engine, the rings and the plugin loader.
# The fuzz tree builds only what its targets reach, and no plugins.
if(NOT CELLNET_ENABLE_FUZZ)
  add_library(cellnet_runtime
    src/supervisor.cpp
    src/device_host.cpp
    src/device_process.cpp
    src/device_reports.cpp
    src/live_ops.cpp
    src/cell_variables.cpp
    src/split_cell.cpp
    src/gate_exchange.cpp
    src/split_launcher.cpp
  )
  add_library(cellnet::runtime ALIAS cellnet_runtime)
  target_include_directories(cellnet_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(cellnet_runtime
    PUBLIC cellnet_core
    PRIVATE cellnet_ipc cellnet_plugin_host cellnet_sim_world nlohmann_json::nlohmann_json Threads::Threads
            $<BUILD_INTERFACE:cellnet_warnings>)
  set_target_properties(cellnet_runtime PROPERTIES EXPORT_NAME runtime)
  # LTTng-UST tracepoints (provider `cellnet`), on by default where liblttng-ust-dev is installed. The
  # provider is compiled into the runtime, so it is never unloaded while a session refers to it.
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(LTTNG_UST QUIET IMPORTED_TARGET lttng-ust)
  endif()
  option(CELLNET_WITH_LTTNG "Emit LTTng-UST tracepoints for firings, commands and statuses" ${LTTNG_UST_FOUND})
  if(CELLNET_WITH_LTTNG)
    if(NOT LTTNG_UST_FOUND)
      message(FATAL_ERROR "CELLNET_WITH_LTTNG is on but lttng-ust was not found (Debian: liblttng-ust-dev)")
    endif()
    # C, and without cellnet_warnings: the project's C++ warning set does not apply to C, and the provider
    # macros are LTTng's code, not ours.
    add_library(cellnet_lttng_probes OBJECT src/lttng/lttng_probes.c)
    target_include_directories(cellnet_lttng_probes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(cellnet_lttng_probes PRIVATE PkgConfig::LTTNG_UST)
    target_sources(cellnet_runtime PRIVATE $<TARGET_OBJECTS:cellnet_lttng_probes>)
    target_compile_definitions(cellnet_runtime PRIVATE CELLNET_WITH_LTTNG)
    target_link_libraries(cellnet_runtime PRIVATE PkgConfig::LTTNG_UST ${CMAKE_DL_LIBS})
  endif()
  install(TARGETS cellnet_runtime EXPORT cellnetTargets)
endif()
