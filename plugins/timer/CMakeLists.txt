# SPDX-License-Identifier: Apache-2.0
cellnet_add_device_plugin(timer timer_device.cpp)
