# SPDX-License-Identifier: Apache-2.0
# The mobile robot: its control laws and simulation as a library (tests use it on its own), and the plugin.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(cellnet_mobile_control STATIC
  src/occupancy_map.cpp src/path_planner.cpp src/wheel_control.cpp src/simulated_robot.cpp
  src/simulated_radio.cpp src/motion_client.cpp src/route_files.cpp src/obstacle_mapping.cpp
  src/pose_estimator.cpp src/simulated_pose_sensors.cpp src/onboard_pose.cpp src/map_samples.cpp)
target_include_directories(cellnet_mobile_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cellnet_mobile_control PUBLIC Eigen3::Eigen PRIVATE cellnet_warnings)
set_target_properties(cellnet_mobile_control PROPERTIES POSITION_INDEPENDENT_CODE ON)

cellnet_add_device_plugin(mobile mobile_device.cpp)
target_link_libraries(cellnet_mobile PRIVATE cellnet_mobile_control cellnet_sim_world)
