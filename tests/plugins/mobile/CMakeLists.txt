# SPDX-License-Identifier: Apache-2.0
# The mobile robot's control laws and simulation on their own (the plugin in a cell is tested in tests/tools).
cellnet_add_test_binary(test_mobile mobile cellnet_mobile_control)
