# The command-line logic is a library so that tests can call it; main.cpp only hands over argv.
add_library(cellnet_cli STATIC
  cli.cpp
  commands.cpp
  check_command.cpp
  export_command.cpp
  sim_command.cpp
  net_input.cpp
  run_command.cpp
  run_outcome.cpp
  live_commands.cpp
  why_command.cpp
  choose_command.cpp
  reload_command.cpp
  cell_client.cpp
  device_command.cpp
  analyze_command.cpp
  import_command.cpp
  vision_command.cpp
  translate_command.cpp
  trace_command.cpp
  tracer.cpp
  trace_decoder.cpp
  trace_record.cpp
  chrome_trace.cpp
  replay_command.cpp
)
target_include_directories(cellnet_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cellnet_cli PUBLIC cellnet::runtime PRIVATE cellnet::plugin_host cellnet::vision_detector cellnet::ipc cellnet::robot_language CLI11::CLI11 nlohmann_json::nlohmann_json cellnet_warnings)

add_executable(cellnet main.cpp)
target_link_libraries(cellnet PRIVATE cellnet_cli cellnet_warnings)
install(TARGETS cellnet)
