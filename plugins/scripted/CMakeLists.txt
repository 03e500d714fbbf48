# SPDX-License-Identifier: Apache-2.0
cellnet_add_device_plugin(scripted scripted_device.cpp)
# Stand-ins may move parts in the simulated world (`move.CMD`, `present.SIGNAL`).
target_link_libraries(cellnet_scripted PRIVATE cellnet_sim_world)
