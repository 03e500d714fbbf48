# Integration tests: they drive build/bin/cellnet as a user does.
cellnet_add_test_binary(test_cli cli cellnet::core nlohmann_json::nlohmann_json)
add_dependencies(test_cli cellnet cellnet_timer cellnet_scripted)
if(CELLNET_ENABLE_ASAN)
  # test_mcc_correctness: under the sanitizers the models above 30,000 states are left to the main tree
  # (reported as skipped there), which keeps the sanitizer run short.
  target_compile_definitions(test_cli PRIVATE CELLNET_MCC_MAX_STATES=30000)
endif()
if(CELLNET_WITH_LTTNG)
  target_compile_definitions(test_cli PRIVATE CELLNET_WITH_LTTNG)  # test_trace_lttng.cpp runs a session
endif()
