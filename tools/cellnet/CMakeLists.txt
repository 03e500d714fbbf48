# SPDX-License-Identifier: Apache-2.0
# `cellnet --version`: the project version and the git revision of the checkout, taken when the build is
# configured. A tree that is not a git checkout of its own (an unpacked source archive) says `unknown`.
set(CELLNET_GIT_REVISION unknown)
find_package(Git QUIET)
if(Git_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE toplevel
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE toplevel_rc)
  if(toplevel_rc EQUAL 0 AND toplevel)
    file(REAL_PATH "${toplevel}" toplevel)
    file(REAL_PATH "${PROJECT_SOURCE_DIR}" source_root)
  endif()
  if(toplevel_rc EQUAL 0 AND toplevel STREQUAL source_root)
    execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE revision
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE revision_rc)
    if(revision_rc EQUAL 0 AND revision)
      set(CELLNET_GIT_REVISION ${revision})
    endif()
  endif()
endif()
configure_file(cellnet_version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cellnet_version.hpp @ONLY)

# The command-line logic is a library so that tests can call it; main.cpp only hands over argv.
add_library(cellnet_cli STATIC
  version.cpp
  cli.cpp
  commands.cpp
  check_command.cpp
  export_command.cpp
  sim_command.cpp
  net_input.cpp
  run_command.cpp
  plugin_dirs.cpp
  run_outcome.cpp
  live_commands.cpp
  list_command.cpp
  stop_command.cpp
  why_command.cpp
  choose_command.cpp
  reload_command.cpp
  cell_client.cpp
  device_command.cpp
  analyze_command.cpp
  progress_line.cpp
  import_command.cpp
  vision_command.cpp
  translate_command.cpp
  trace_command.cpp
  tracer.cpp
  trace_decoder.cpp
  trace_record.cpp
  trace_follower.cpp
  web_command.cpp
  web_server.cpp
  web_live_cell.cpp
  web_client_queue.cpp
  web_static_files.cpp
  web_token.cpp
  net_layout_file.cpp
  web_replay.cpp
  chrome_trace.cpp
  svg_render.cpp
  replay_command.cpp
  stats_command.cpp
  workflow_command.cpp
  teach_command.cpp
  teach_actions.cpp
)
target_include_directories(cellnet_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                       PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cellnet_cli PUBLIC cellnet::runtime PRIVATE cellnet::plugin_host cellnet::ipc cellnet::robot_language CLI11::CLI11 nlohmann_json::nlohmann_json cellnet_warnings)

# `export --to svg` draws with Graphviz's library where it is installed (Debian libgraphviz-dev); without it the
# command says to use --to dot. Only svg_render.cpp sees the define and only svg_render_library.cpp the headers
# (under /usr/include), so the other files' compiler-cache entries stay the same either way.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GRAPHVIZ QUIET libgvc)
endif()
if(GRAPHVIZ_FOUND)
  set_source_files_properties(svg_render.cpp PROPERTIES COMPILE_DEFINITIONS CELLNET_WITH_GRAPHVIZ)
else()
  message(STATUS "cellnet: Graphviz's library (libgraphviz-dev) not found: `export --to svg` will name --to dot")
endif()

add_executable(cellnet main.cpp)
target_link_libraries(cellnet PRIVATE cellnet_cli cellnet_warnings)
add_dependencies(cellnet cellnet_ipc_dds)  # loaded by the runtime when a cell uses DDS (ipc/dds_library.hpp)
install(TARGETS cellnet)

# Command libraries: the part of a command that needs a heavy library, which the binary opens (own_library.hpp)
# only when that command runs, from its own tree's plugin directory (build/lib; installed in plugins/CMakeLists.txt's
# CELLNET_INSTALL_PLUGINDIR, lib/<multiarch>/cellnet). Built with the binary, so a build of `cellnet` has them.
function(cellnet_add_command_library name)
  add_library(${name} MODULE ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE cellnet_warnings)
  set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  add_dependencies(cellnet ${name})
  install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/cellnet)
endfunction()

# `vision detect` (vision_detect_library.h): OpenCV's image codecs pull in about 125 shared libraries (GDAL,
# poppler, HDF5, ...) that no other command needs.
cellnet_add_command_library(cellnet_vision_command vision_detect_library.cpp)
target_link_libraries(cellnet_vision_command PRIVATE cellnet::vision_detector cellnet::base nlohmann_json::nlohmann_json)

# `export --to svg` (svg_render_library.h): Graphviz's layout and drawing.
if(GRAPHVIZ_FOUND)
  cellnet_add_command_library(cellnet_svg_render svg_render_library.cpp)
  target_link_libraries(cellnet_svg_render PRIVATE ${GRAPHVIZ_LINK_LIBRARIES})
endif()
