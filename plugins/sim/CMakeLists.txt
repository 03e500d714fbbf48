# SPDX-License-Identifier: Apache-2.0
# The simulated world the devices' simulation backends share (parts, the mobile robot's pose).
# A run object of its cell (cellnet/plugin/run_objects.hpp): a fresh start of the cell removes it.
add_library(cellnet_sim_world STATIC src/world.cpp)
target_include_directories(cellnet_sim_world
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cellnet_sim_world PUBLIC cellnet::plugin_sdk Threads::Threads PRIVATE rt $<BUILD_INTERFACE:cellnet_warnings>)
set_target_properties(cellnet_sim_world PROPERTIES EXPORT_NAME sim_world)
install(TARGETS cellnet_sim_world EXPORT cellnetTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
