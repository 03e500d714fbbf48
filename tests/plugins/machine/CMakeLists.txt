# SPDX-License-Identifier: Apache-2.0
# The machine plugin: the chucking cell of paper Fig. 3 against the simulated machining station.
cellnet_add_test_binary(test_machine machine cellnet_machine_io nlohmann_json::nlohmann_json)
add_dependencies(test_machine cellnet cellnet_machine cellnet_scripted)
# The Fig. 3 station as a Modbus TCP server (libmodbus's server side) in a process of its own.
add_executable(modbus_lathe_server modbus_lathe_server.cpp)
target_link_libraries(modbus_lathe_server PRIVATE cellnet_machine_io cellnet_warnings)
add_dependencies(test_machine modbus_lathe_server)
target_compile_definitions(test_machine PRIVATE CELLNET_MODBUS_LATHE_SERVER="$<TARGET_FILE:modbus_lathe_server>")
