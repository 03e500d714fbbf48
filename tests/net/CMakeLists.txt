# SPDX-License-Identifier: Apache-2.0
# Every tests/net/test_*.cpp goes into one binary, so adding a test file needs no edit here.
cellnet_add_test_binary(test_net net cellnet::net nlohmann_json::nlohmann_json)
