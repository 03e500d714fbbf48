# SPDX-License-Identifier: Apache-2.0
# The hand: its model and simulation backend (a library the arm links too, so the arm's OPEN, CLOSE and
# GRASP statements drive the same model), and the hand device plugin.
add_library(cellnet_hand_sim STATIC src/hand_model.cpp src/hand_sim.cpp src/slip_fault.cpp src/sim_gripper.cpp)
target_include_directories(cellnet_hand_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cellnet_hand_sim PUBLIC cellnet::plugin_sdk cellnet_sim_world PRIVATE cellnet_warnings)

cellnet_add_device_plugin(hand hand_device.cpp)
target_link_libraries(cellnet_hand PRIVATE cellnet_hand_sim)
