# SPDX-License-Identifier: Apache-2.0
# Integration tests: they drive build/bin/cellnet as a user does.
cellnet_add_test_binary(test_cli cli cellnet::runtime cellnet::ipc nlohmann_json::nlohmann_json)
target_link_libraries(test_cli PRIVATE cellnet_sim_world cellnet_mobile_control cellnet::robot_language)
# test_cli_ros_topics.cpp: a stand-in ROS 2 node (tests/support/ros2_node.hpp) on Cyclone's C API, with the
# std_msgs types cellnet_dds carries, and its loopback-only configuration.
target_link_libraries(test_cli PRIVATE cellnet_dds CycloneDDS::ddsc)
target_include_directories(test_cli PRIVATE $<TARGET_PROPERTY:cellnet_dds_idl,INTERFACE_INCLUDE_DIRECTORIES>)
add_dependencies(test_cli cellnet cellnet_man_pages cellnet_timer cellnet_scripted cellnet_mobile cellnet_vision cellnet_arm)
if(CELLNET_ENABLE_ASAN)
  # test_mcc_correctness: under the sanitizers the models above 30,000 states are left to the main tree
  # (reported as skipped there), which keeps the sanitizer run short.
  target_compile_definitions(test_cli PRIVATE CELLNET_MCC_MAX_STATES=30000)
  # test_cli_liveops: 60 reloads in the main tree, 30 under the sanitizers (each is a cellnet process).
  target_compile_definitions(test_cli PRIVATE CELLNET_RELOAD_COUNT=30)
  # test_cli_resume: the carrying cell under kills runs on a slower cell clock with a longer heartbeat.
  target_compile_definitions(test_cli PRIVATE CELLNET_SANITIZED)
endif()
if(CELLNET_WITH_LTTNG)
  target_compile_definitions(test_cli PRIVATE CELLNET_WITH_LTTNG)  # test_trace_lttng.cpp runs a session
endif()

add_subdirectory(web)
