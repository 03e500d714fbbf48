# SPDX-License-Identifier: Apache-2.0
# Each fuzz target is built two ways: with libFuzzer in the fuzz tree (clang; run with a fixed seed and a
# bounded number of runs), and elsewhere as a replay of its seed corpus, so the corpus is a regression test.
function(cellnet_add_fuzzer name source corpus)
  if(CELLNET_ENABLE_FUZZ)
    add_executable(${name} ${source})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE ${ARGN})
    set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                     $<TARGET_FILE:${name}> -seed=1 -runs=200000 -max_total_time=30 -timeout=10
                     -rss_limit_mb=2048 ${work} ${CMAKE_CURRENT_SOURCE_DIR}/${corpus})
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 120)
    file(MAKE_DIRECTORY ${work})
  elseif(CELLNET_BUILD_TESTS)
    add_executable(${name}_replay ${source} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    target_link_libraries(${name}_replay PRIVATE ${ARGN})
    add_test(NAME ${name}_corpus COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/${corpus})
    set_tests_properties(${name}_corpus PROPERTIES LABELS fuzz)
  endif()
endfunction()

cellnet_add_fuzzer(fuzz_net_reader fuzz_net_reader.cpp corpus/net_reader cellnet::engine)
cellnet_add_fuzzer(fuzz_ipc_decoder fuzz_ipc_decoder.cpp corpus/ipc_decoder cellnet::ipc)
cellnet_add_fuzzer(fuzz_pnml_reader fuzz_pnml_reader.cpp corpus/pnml_reader cellnet::analysis)
