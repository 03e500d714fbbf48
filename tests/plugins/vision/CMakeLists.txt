# The part detector on rendered images, `cellnet vision detect`, and the vision plugin in a real cell.
cellnet_add_test_binary(test_vision vision cellnet::vision_detector cellnet_sim_world opencv_imgcodecs
                        nlohmann_json::nlohmann_json)
add_dependencies(test_vision cellnet cellnet_vision)
