find_package(benchmark REQUIRED)
# Debian's libiceoryx-posh-dev (tools/setup.sh installs it); without it BM_PingPong/iceoryx is left out.
find_package(iceoryx_posh CONFIG QUIET)

# bench_ipc: the cell ring against Boost.Interprocess message_queue, iceoryx, a Unix socket and the cache-line floor.
add_executable(bench_ipc bench_ipc.cpp)
target_link_libraries(bench_ipc PRIVATE cellnet::ipc benchmark::benchmark Threads::Threads
                                        $<BUILD_INTERFACE:cellnet_warnings>)
if(iceoryx_posh_FOUND)
  target_compile_definitions(bench_ipc PRIVATE CELLNET_BENCH_ICEORYX)
  target_link_libraries(bench_ipc PRIVATE iceoryx_posh::iceoryx_posh)
else()
  message(STATUS "iceoryx_posh not found: bench_ipc runs without BM_PingPong/iceoryx")
endif()
