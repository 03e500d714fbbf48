# SPDX-License-Identifier: Apache-2.0
# The robot language: sequence programs, position data, and the VAL II translator. Of the core it uses only
# base: the arm plugin links it, and so does `cellnet translate`.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(cellnet_robot_language STATIC
  src/problem.cpp
  src/program_parser.cpp
  src/position_data.cpp
  src/position_writer.cpp
  src/val_translator.cpp
)
add_library(cellnet::robot_language ALIAS cellnet_robot_language)
target_include_directories(cellnet_robot_language PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# base for the did-you-mean hint of the net files, so both speak alike.
target_link_libraries(cellnet_robot_language PUBLIC Eigen3::Eigen cellnet::base PRIVATE cellnet_warnings)
