# SPDX-License-Identifier: Apache-2.0
# The plugin SDK (headers only: all a plugin author links), the host-side loader (host/), and the device plugins.
add_library(cellnet_plugin_sdk INTERFACE)
add_library(cellnet::plugin_sdk ALIAS cellnet_plugin_sdk)
target_include_directories(cellnet_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(cellnet_plugin_sdk INTERFACE cxx_std_20)
set_target_properties(cellnet_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
install(TARGETS cellnet_plugin_sdk EXPORT cellnetTargets)
install(DIRECTORY sdk/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Where the plugins are installed: GNUInstallDirs' libdir (lib/x86_64-linux-gnu under a /usr prefix on Debian).
set(CELLNET_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/cellnet)
add_subdirectory(host)

# A device plugin: a shared library named libcellnet_NAME.so in build/lib/, exporting only its entry.
function(cellnet_add_device_plugin name)
  add_library(cellnet_${name} MODULE ${ARGN})
  target_link_libraries(cellnet_${name} PRIVATE cellnet::plugin_sdk $<BUILD_INTERFACE:cellnet_warnings>)
  set_target_properties(cellnet_${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS cellnet_${name} LIBRARY DESTINATION ${CELLNET_INSTALL_PLUGINDIR})
endfunction()

add_subdirectory(sim)
add_subdirectory(robot_language)
add_subdirectory(hand)
add_subdirectory(arm)
add_subdirectory(timer)
add_subdirectory(scripted)
add_subdirectory(mobile)
add_subdirectory(template)
add_subdirectory(vision)
add_subdirectory(machine)
