
# bench_analysis: state-space exploration on the MCC performance tier (issue 3).
find_package(benchmark REQUIRED)
add_executable(bench_analysis bench_analysis.cpp)
target_link_libraries(bench_analysis PRIVATE cellnet::core benchmark::benchmark cellnet_warnings)
target_compile_definitions(bench_analysis PRIVATE CELLNET_MCC_DEFAULT_DIR="${CMAKE_SOURCE_DIR}/../shared/mcc")
