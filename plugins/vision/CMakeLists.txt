# SPDX-License-Identifier: Apache-2.0
# The part detector (a static library the vision plugin and `cellnet vision detect` share) and the vision plugin.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(cellnet_vision_detector STATIC
  detector/part_detector.cpp
  detector/part_renderer.cpp
  detector/image_file_detection.cpp
  detector/part_annotation.cpp)
add_library(cellnet::vision_detector ALIAS cellnet_vision_detector)
target_include_directories(cellnet_vision_detector PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(cellnet_vision_detector PUBLIC opencv_core opencv_imgproc PRIVATE opencv_imgcodecs cellnet_warnings)

cellnet_add_device_plugin(vision
  vision_device.cpp
  frame_source.cpp
  sim_camera.cpp
  directory_source.cpp
  capture_source.cpp)
target_link_libraries(cellnet_vision PRIVATE cellnet_vision_detector cellnet_sim_world opencv_imgcodecs opencv_videoio)
