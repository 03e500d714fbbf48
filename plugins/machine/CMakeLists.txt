# SPDX-License-Identifier: Apache-2.0
# The machine device: digital I/O of a machine (the lathe and feeder of paper Fig. 3), simulated or over
# Modbus TCP (libmodbus). The I/O sequences, the simulated station and the Modbus backend are a static
# library so tests (and the Modbus lathe server the tests run) use them without a cell.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)
add_library(cellnet_machine_io STATIC io_sequence.cpp sim_lathe.cpp modbus_io.cpp)
target_include_directories(cellnet_machine_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(cellnet_machine_io PUBLIC cellnet_sim_world PkgConfig::MODBUS Threads::Threads PRIVATE cellnet_warnings)

cellnet_add_device_plugin(machine machine_device.cpp)
target_link_libraries(cellnet_machine PRIVATE cellnet_machine_io)
