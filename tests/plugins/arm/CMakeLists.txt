# SPDX-License-Identifier: Apache-2.0
# The arm's control laws, and the arm and hand plugins in a real cell.
cellnet_add_test_binary(test_arm arm cellnet_arm_control cellnet::robot_language cellnet_sim_world)
target_compile_definitions(test_arm PRIVATE CELLNET_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
add_dependencies(test_arm cellnet_arm cellnet_hand cellnet)
