# SPDX-License-Identifier: Apache-2.0
# The host side of the plugin boundary: opening and checking plugin libraries. The supervisor and the
# command line link it; a plugin never does (it links only cellnet::plugin_sdk).
add_library(cellnet_plugin_host STATIC src/plugin_library.cpp src/plugin_search_path.cpp src/own_library.cpp)
add_library(cellnet::plugin_host ALIAS cellnet_plugin_host)
target_include_directories(cellnet_plugin_host PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cellnet_plugin_host PUBLIC cellnet_plugin_sdk PRIVATE ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:cellnet_warnings>)
# The installed plugin directory relative to the installed binary, so an install tree found anywhere finds its plugins.
file(RELATIVE_PATH cellnet_plugin_dir_from_bindir /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CELLNET_INSTALL_PLUGINDIR})
target_compile_definitions(cellnet_plugin_host PRIVATE CELLNET_PLUGIN_DIR_FROM_BINDIR="${cellnet_plugin_dir_from_bindir}")
set_target_properties(cellnet_plugin_host PROPERTIES EXPORT_NAME plugin_host)
install(TARGETS cellnet_plugin_host EXPORT cellnetTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
