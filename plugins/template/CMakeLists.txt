# SPDX-License-Identifier: Apache-2.0
# A device plugin, buildable out of tree against an installed cellnet:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/opt/cellnet && cmake --build build
# Inside the cellnet tree it is built like the other plugins.
cmake_minimum_required(VERSION 3.25)
project(cellnet_template_device LANGUAGES CXX)

if(NOT TARGET cellnet::plugin_sdk)
  find_package(cellnet REQUIRED)
endif()

add_library(cellnet_template MODULE template_device.cpp)
target_link_libraries(cellnet_template PRIVATE cellnet::plugin_sdk)
target_compile_features(cellnet_template PRIVATE cxx_std_20)
# Only the entry function needs to be visible; everything else stays inside the plugin.
set_target_properties(cellnet_template PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
