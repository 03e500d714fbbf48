# SPDX-License-Identifier: Apache-2.0
# Every tests/runtime/test_*.cpp goes into one binary, so adding a test file needs no edit here.
cellnet_add_test_binary(test_runtime runtime cellnet::runtime cellnet::ipc cellnet::plugin_host cellnet::plugin_sdk nlohmann_json::nlohmann_json)
# White-box: the router and fleet tests build the supervisor's private units (core/runtime/src) on their own,
# without a whole cell.
target_include_directories(test_runtime PRIVATE ${CMAKE_SOURCE_DIR}/core/runtime/src)
