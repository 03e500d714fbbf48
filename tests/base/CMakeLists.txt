# SPDX-License-Identifier: Apache-2.0
# Every tests/base/test_*.cpp goes into one binary, so adding a test file needs no edit here.
cellnet_add_test_binary(test_base base cellnet::base)
