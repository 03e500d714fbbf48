# Integration tests: they drive build/bin/cellnet as a user does.
cellnet_add_test_binary(test_cli cli cellnet::core nlohmann_json::nlohmann_json)
add_dependencies(test_cli cellnet cellnet_timer cellnet_scripted)
