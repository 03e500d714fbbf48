# SPDX-License-Identifier: Apache-2.0
# Plugin tests load real shared libraries: the timer plugin and fixtures built here.
add_library(fixture_no_entry MODULE fixtures/no_entry_plugin.cpp)
add_library(fixture_wrong_abi MODULE fixtures/wrong_abi_plugin.cpp)
target_link_libraries(fixture_wrong_abi PRIVATE cellnet::plugin_sdk)
add_library(fixture_older_table MODULE fixtures/older_table_plugin.cpp)
target_link_libraries(fixture_older_table PRIVATE cellnet::plugin_sdk)
foreach(fixture fixture_no_entry fixture_wrong_abi fixture_older_table)
  set_target_properties(${fixture} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures
                                              CXX_VISIBILITY_PRESET hidden)
endforeach()

cellnet_add_test_binary(test_plugins plugins cellnet::plugin_host)
target_compile_definitions(test_plugins PRIVATE
  CELLNET_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}"
  CELLNET_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_dependencies(test_plugins cellnet_timer cellnet_scripted fixture_no_entry fixture_wrong_abi fixture_older_table)

# The "add a device plugin" walk-through of plugins/README.md, end to end (not under the sanitizers: it installs
# this tree and builds against it with the plain compiler).
if(NOT CELLNET_ENABLE_ASAN)
  add_test(NAME plugins.OutOfTreeTemplatePluginRunsACellToCompletion
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/out-of-tree)
  set_tests_properties(plugins.OutOfTreeTemplatePluginRunsACellToCompletion PROPERTIES LABELS plugins TIMEOUT 300)
endif()
