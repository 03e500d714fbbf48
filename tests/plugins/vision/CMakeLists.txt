# SPDX-License-Identifier: Apache-2.0
# The part detector on rendered images, `cellnet vision detect`, and the vision plugin in a real cell, among
# them a video file played as a camera with the arm grasping what it shows.
cellnet_add_test_binary(test_vision vision cellnet::vision_detector cellnet_sim_world opencv_imgcodecs
                        opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json)
add_dependencies(test_vision cellnet cellnet_vision cellnet_arm)
