# SPDX-License-Identifier: Apache-2.0
# One executable per unit; every test case is its own ctest test, so ctest -j runs them side by side
# (each uses segment names that contain its pid).
foreach(unit spsc_ring message trace_ring cell_segment peer_liveness shared_variable pid_lock control_socket doorbell
             gate_transport dds_gate_transport dds_control_relay cell_directory)
  add_executable(test_ipc_${unit} test_${unit}.cpp)
  target_link_libraries(test_ipc_${unit} PRIVATE cellnet::ipc GTest::gtest_main $<BUILD_INTERFACE:cellnet_warnings>)
  target_include_directories(test_ipc_${unit} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(test_ipc_${unit} TEST_PREFIX "ipc." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endforeach()
# The DDS classes' own tests link them directly (the program loads them from libcellnet_ipc_dds.so).
target_link_libraries(test_ipc_dds_gate_transport PRIVATE cellnet_dds)
target_link_libraries(test_ipc_dds_control_relay PRIVATE cellnet_dds)
