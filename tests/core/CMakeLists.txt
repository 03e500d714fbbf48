# Every tests/core/test_*.cpp goes into one binary, so adding a test file needs no edit here.
file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_core ${core_test_sources})
target_link_libraries(test_core PRIVATE cellnet::core GTest::gtest_main cellnet_warnings)
target_include_directories(test_core PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_core PRIVATE
  CELLNET_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CELLNET_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
