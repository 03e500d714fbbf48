find_package(benchmark REQUIRED)

# bench_ipc: the cell ring against Boost.Interprocess message_queue, a Unix socket and the cache-line floor.
add_executable(bench_ipc bench_ipc.cpp)
target_link_libraries(bench_ipc PRIVATE cellnet::ipc benchmark::benchmark Threads::Threads
                                        $<BUILD_INTERFACE:cellnet_warnings>)
