# The machine device: digital I/O of a machine (the lathe and feeder of paper Fig. 3), simulated backends.
# The I/O sequences and the simulated station are a static library so tests drive them without a cell.
add_library(cellnet_machine_io STATIC io_sequence.cpp sim_lathe.cpp)
target_include_directories(cellnet_machine_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(cellnet_machine_io PUBLIC cellnet_sim_world PRIVATE cellnet_warnings)

cellnet_add_device_plugin(machine machine_device.cpp)
target_link_libraries(cellnet_machine PRIVATE cellnet_machine_io)
