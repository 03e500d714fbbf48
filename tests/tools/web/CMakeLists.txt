# SPDX-License-Identifier: Apache-2.0
# `cellnet web`: its parts in gtest (and the Chrome trace writer's, another part of cellnet_cli), and the page in a real browser (Debian's chromium, headless, driven by
# playwright-core with `node --test`).
cellnet_add_test_binary(test_web web cellnet_cli cellnet::ipc nlohmann_json::nlohmann_json)
# test_trace_sample_values.cpp writes samples with the supervisor's own trace writer (core/runtime/src/trace).
target_link_libraries(test_web PRIVATE cellnet::runtime)
target_include_directories(test_web PRIVATE ${CMAKE_SOURCE_DIR}/core/runtime/src)
add_dependencies(test_web cellnet cellnet_web_page cellnet_scripted cellnet_vision cellnet_arm cellnet_mobile)

set(browser_tests ${CMAKE_CURRENT_SOURCE_DIR}/live_page.test.mjs)
if(CELLNET_ENABLE_ASAN)
  # A sanitized cellnet under a browser on two busy cores is slow to no purpose: the main tree runs these.
  add_test(NAME WebPage.InChromium COMMAND ${CMAKE_COMMAND} -E echo
           "browser tests skipped in the sanitizer tree: run them in the main tree (build/)")
  set_tests_properties(WebPage.InChromium PROPERTIES LABELS web)
else()
  add_test(NAME WebPage.InChromium
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_tests.sh ${browser_tests})
  set_tests_properties(WebPage.InChromium PROPERTIES
    LABELS web TIMEOUT 600 SKIP_RETURN_CODE 77
    ENVIRONMENT "CELLNET_BINARY_DIR=${CMAKE_BINARY_DIR};CELLNET_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endif()
