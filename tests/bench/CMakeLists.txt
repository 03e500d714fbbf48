# SPDX-License-Identifier: Apache-2.0
find_package(benchmark REQUIRED)

# One binary per part; tools/bench.sh runs every build/bin/bench_* with JSON output into build/bench/.
function(cellnet_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark cellnet_warnings)
  target_compile_definitions(${name} PRIVATE CELLNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()

cellnet_add_benchmark(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE cellnet::engine)

# bench_ipc: the cell ring against Boost.Interprocess message_queue, iceoryx, a Unix socket and the cache-line
# floor. Debian's libiceoryx-posh-dev (tools/setup.sh installs it); without it BM_PingPong/iceoryx is left out.
find_package(iceoryx_posh CONFIG QUIET)
cellnet_add_benchmark(bench_ipc bench_ipc.cpp)
target_link_libraries(bench_ipc PRIVATE cellnet::ipc Threads::Threads)
if(iceoryx_posh_FOUND)
  target_compile_definitions(bench_ipc PRIVATE CELLNET_BENCH_ICEORYX)
  target_link_libraries(bench_ipc PRIVATE iceoryx_posh::iceoryx_posh)
else()
  message(STATUS "iceoryx_posh not found: bench_ipc runs without BM_PingPong/iceoryx")
endif()

# bench_gate: BM_GateMessage/{shm,dds,dds_raw}, a split cell's gate message between two processes (issue 15).
cellnet_add_benchmark(bench_gate bench_gate.cpp)
target_link_libraries(bench_gate PRIVATE cellnet_dds CycloneDDS::ddsc)
target_include_directories(bench_gate PRIVATE $<TARGET_PROPERTY:cellnet_dds_idl,INTERFACE_INCLUDE_DIRECTORIES>)
# bench_shared_transition: BM_SharedTransition/{shm,dds}, a shared transition's handshake between two controllers'
# engines and gate exchanges (the runtime's private split/gate_exchange.hpp), one process each (issue 15).
cellnet_add_benchmark(bench_shared_transition bench_shared_transition.cpp)
target_link_libraries(bench_shared_transition PRIVATE cellnet::runtime cellnet_dds rt)
target_include_directories(bench_shared_transition PRIVATE ${CMAKE_SOURCE_DIR}/core/runtime/src)

# bench_analysis: state-space exploration on the MCC performance tier (issue 3); the models are found through
# CELLNET_MCC_DIR, default ../shared/mcc beside the checkout.
# baseline_search.cpp is the plain search it is measured against (test code, also compiled into test_analysis).
cellnet_add_benchmark(bench_analysis bench_analysis.cpp baseline_search.cpp)
target_link_libraries(bench_analysis PRIVATE cellnet::analysis)
# The contest instances too big to enumerate are generated into the build tree (tests/support/mcc_families.hpp).
target_include_directories(bench_analysis PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_analysis PRIVATE CELLNET_BINARY_DIR="${CMAKE_BINARY_DIR}")

# bench_net: PNML load speed on the largest MCC models (issue 17: the XML parser).
cellnet_add_benchmark(bench_net bench_net.cpp)
target_link_libraries(bench_net PRIVATE cellnet::net)

# bench_runtime: BM_GateToCommand (issue 5, issue 7's tracing overhead) with the real supervisor and a real relay
# plugin built here (not installed), in-process and as `cellnet device` processes.
add_library(cellnet_bench_relay MODULE bench_relay_device.cpp)
target_link_libraries(cellnet_bench_relay PRIVATE cellnet::plugin_sdk cellnet_warnings rt)
set_target_properties(cellnet_bench_relay PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                                                     LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
cellnet_add_benchmark(bench_runtime bench_runtime.cpp)
target_link_libraries(bench_runtime PRIVATE cellnet::runtime cellnet::ipc Threads::Threads rt)
target_compile_definitions(bench_runtime PRIVATE CELLNET_BINARY_DIR="${CMAKE_BINARY_DIR}"
                                                 CELLNET_BENCH_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins")
add_dependencies(bench_runtime cellnet cellnet_bench_relay)

# bench_vision: one IDENTIFY's work, rendering the simulated camera's frame and detecting its parts (issue 6).
cellnet_add_benchmark(bench_vision bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE cellnet::vision_detector)

# bench_web: BM_WebEventToClient (issue 16), a firing of a real cell to its frame at a `cellnet web` client, beside
# `cellnet trace`'s latency in the same run.
cellnet_add_benchmark(bench_web bench_web.cpp)
target_link_libraries(bench_web PRIVATE cellnet::ipc nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(bench_web PRIVATE CELLNET_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(bench_web cellnet cellnet_scripted)
