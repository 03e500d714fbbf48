# SPDX-License-Identifier: Apache-2.0
# The robot language: sequence programs, position data, and their translation to VAL.
cellnet_add_test_binary(test_robot_language robot_language cellnet::robot_language)
