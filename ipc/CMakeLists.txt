add_library(cellnet_ipc
  src/wait_policy.cpp
  src/message.cpp
  src/names.cpp
  src/cell_segment.cpp
  src/endpoint.cpp
  src/control_socket.cpp
  src/cell_directory.cpp
  src/gate_transport.cpp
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
