add_library(cellnet_core
  src/diagnostic.cpp
  src/net.cpp
  src/gate.cpp
  src/yaml_net_reader.cpp
  src/net_validator.cpp
  src/net_loader.cpp
  src/compiled_net.cpp
  src/engine.cpp
  src/yaml_net_writer.cpp
  src/dot_writer.cpp
  src/table_writer.cpp
  src/sim_script.cpp
  src/simulator.cpp
  src/cell_config.cpp
  src/xml_reader.cpp
  src/pnml_reader.cpp
  src/pnml_writer.cpp
  src/state_space.cpp
  src/structural_analysis.cpp
  src/analysis.cpp
  src/analysis_report.cpp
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
  )
  add_library(cellnet::runtime ALIAS cellnet_runtime)
  target_include_directories(cellnet_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(cellnet_runtime
    PUBLIC cellnet_core
    PRIVATE cellnet_ipc cellnet_plugin_host nlohmann_json::nlohmann_json Threads::Threads $<BUILD_INTERFACE:cellnet_warnings>)
  set_target_properties(cellnet_runtime PROPERTIES EXPORT_NAME runtime)
  install(TARGETS cellnet_runtime EXPORT cellnetTargets)
endif()
