# SPDX-License-Identifier: Apache-2.0
# The arm: its control (servo seam and simulated drives, the articulated arm's kinematics, trajectories,
# tracking controller, program runner) as a library the tests drive directly, and the arm device plugin.
add_library(cellnet_arm_control STATIC
  src/sim_servo.cpp
  src/trajectory.cpp
  src/motion_controller.cpp
  src/program_runner.cpp
  src/arm_params.cpp
  src/kinematics.cpp
  src/articulated_servo.cpp
)
target_include_directories(cellnet_arm_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cellnet_arm_control PUBLIC cellnet::robot_language cellnet::plugin_sdk PRIVATE cellnet_warnings)

cellnet_add_device_plugin(arm arm_device.cpp)
target_link_libraries(cellnet_arm PRIVATE cellnet_arm_control cellnet_hand_sim)
