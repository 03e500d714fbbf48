# SPDX-License-Identifier: Apache-2.0
# The gate messages' DDS types (idl/gate_message.idl) and the ROS 2 topics' (idl/std_msgs.idl), compiled to C by
# Cyclone's idlc into a library of their own: generated code is not held to our warnings. Its objects go into
# cellnet_dds.
idlc_generate(TARGET cellnet_dds_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/gate_message.idl
                                          ${CMAKE_CURRENT_SOURCE_DIR}/idl/std_msgs.idl)
add_library(cellnet_dds_types OBJECT)
target_link_libraries(cellnet_dds_types PUBLIC cellnet_dds_idl CycloneDDS::ddsc)

add_library(cellnet_ipc
  src/wait_policy.cpp
  src/message.cpp
  src/names.cpp
  src/cell_segment.cpp
  src/endpoint.cpp
  src/control_socket.cpp
  src/cell_directory.cpp
  src/gate_transport.cpp
  src/ros_topics.cpp
)
add_library(cellnet::ipc ALIAS cellnet_ipc)
target_include_directories(cellnet_ipc
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# nlohmann_json is in control_socket.hpp's API; Boost.Interprocess stays inside src/.
target_link_libraries(cellnet_ipc PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                                  PRIVATE $<BUILD_INTERFACE:cellnet_warnings>)
set_target_properties(cellnet_ipc PROPERTIES OUTPUT_NAME cellnet_ipc)
set_target_properties(cellnet_ipc PROPERTIES EXPORT_NAME ipc)
install(TARGETS cellnet_ipc EXPORT cellnetTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# The DDS classes, the only code of cellnet that links Cyclone DDS (and through it libssl, libcrypto and iceoryx,
# 2.8 MB resident): a static library for their own tests and benchmarks, and libcellnet_ipc_dds.so (dds_library.hpp),
# which the runtime opens only when a cell asks for DDS, so that `cellnet analyze` and the other commands never map
# it. Not installed as a library to link: the module is cellnet's own, found beside its plugins.
add_library(cellnet_dds STATIC
  src/dds_domain.cpp
  src/dds_gate_transport.cpp
  src/dds_ros_topics.cpp
  src/dds_control_relay.cpp
)
target_include_directories(cellnet_dds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cellnet_dds PUBLIC cellnet_ipc PRIVATE cellnet_warnings cellnet_dds_types CycloneDDS::ddsc)

add_library(cellnet_ipc_dds MODULE src/dds_library.cpp)
target_link_libraries(cellnet_ipc_dds PRIVATE cellnet_dds cellnet_warnings)
set_target_properties(cellnet_ipc_dds PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Only the table is exported: the static libraries' copies of cellnet_ipc stay the module's own.
target_link_options(cellnet_ipc_dds PRIVATE -Wl,--exclude-libs,ALL)
install(TARGETS cellnet_ipc_dds LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/cellnet)
