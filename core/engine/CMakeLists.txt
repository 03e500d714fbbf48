# SPDX-License-Identifier: Apache-2.0
# Paper eq. 1 and 2, event-driven, and its drivers without devices: the simulator, signal scripts, replay.
cellnet_add_core_library(engine
  SOURCES
    src/engine.cpp
    src/engine_state.cpp
    src/simulator.cpp
    src/sim_script.cpp
    src/replay.cpp
    src/sample_feed.cpp
  PUBLIC cellnet::net
  PRIVATE yaml-cpp)
