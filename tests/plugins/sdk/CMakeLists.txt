# SPDX-License-Identifier: Apache-2.0
# The SDK on its own: the typed parameter table and its parser, as a plugin author uses them.
cellnet_add_test_binary(test_plugin_sdk sdk cellnet::plugin_sdk)
