# SPDX-License-Identifier: Apache-2.0
# Every tests/analysis/test_*.cpp goes into one binary, so adding a test file needs no edit here.
cellnet_add_test_binary(test_analysis analysis cellnet::analysis)
# The baseline search lives with the benchmarks that measure against it; one test checks it agrees with the
# explorer. The engine is linked for the test that engine and explorer enable the same transitions.
target_sources(test_analysis PRIVATE ${CMAKE_SOURCE_DIR}/tests/bench/baseline_search.cpp)
target_include_directories(test_analysis PRIVATE ${CMAKE_SOURCE_DIR}/tests/bench)
target_link_libraries(test_analysis PRIVATE cellnet::engine)
# The state store's widening is tested on the store itself, an internal class of the analysis library.
target_include_directories(test_analysis PRIVATE ${CMAKE_SOURCE_DIR}/core/analysis/src)
