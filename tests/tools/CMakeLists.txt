# Integration tests: they drive build/bin/cellnet as a user does.
file(GLOB cli_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_cli ${cli_test_sources})
target_link_libraries(test_cli PRIVATE cellnet::core GTest::gtest_main nlohmann_json::nlohmann_json cellnet_warnings)
target_include_directories(test_cli PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_cli PRIVATE
  CELLNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CELLNET_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_cli cellnet)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
if(CELLNET_ENABLE_ASAN)
  # test_mcc_correctness: under the sanitizers the models above 30,000 states are left to the main tree
  # (reported as skipped there), which keeps the sanitizer run short.
  target_compile_definitions(test_cli PRIVATE CELLNET_MCC_MAX_STATES=30000)
endif()
