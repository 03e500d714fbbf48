# Analysis and PNML tests (issue 3). One executable per test file.
function(cellnet_analysis_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE cellnet::core GTest::gtest_main cellnet_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

cellnet_analysis_test(test_pnml)
cellnet_analysis_test(test_analysis)

# Drives the cellnet binary the way a user does; finds ../shared/mcc through CELLNET_MCC_DIR.
add_executable(test_mcc_correctness test_mcc_correctness.cpp)
target_link_libraries(test_mcc_correctness PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json cellnet_warnings)
target_compile_definitions(test_mcc_correctness PRIVATE
  CELLNET_BINARY="$<TARGET_FILE:cellnet>"
  CELLNET_MCC_DEFAULT_DIR="${CMAKE_SOURCE_DIR}/../shared/mcc")
if(CELLNET_ENABLE_ASAN)
  # Under the sanitizers the models above 30,000 states are left to the main tree (reported as skipped).
  target_compile_definitions(test_mcc_correctness PRIVATE CELLNET_MCC_MAX_STATES=30000)
endif()
add_dependencies(test_mcc_correctness cellnet)
gtest_discover_tests(test_mcc_correctness DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mcc TIMEOUT 300)
