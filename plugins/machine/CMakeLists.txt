# The machine device: digital I/O of a machine (the lathe and feeder of paper Fig. 3), simulated backends.
cellnet_add_device_plugin(machine
  machine_device.cpp
  io_sequence.cpp
  sim_lathe.cpp)
target_link_libraries(cellnet_machine PRIVATE cellnet_sim_world)
