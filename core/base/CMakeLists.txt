# SPDX-License-Identifier: Apache-2.0
# The vocabulary under everything: diagnostics, suggestions, paths, quoting, hashing. Uses nothing of cellnet.
cellnet_add_core_library(base
  SOURCES src/diagnostic.cpp src/compiler_style.cpp src/hash.cpp src/text_file.cpp)
# yaml_marks.hpp is inline over yaml-cpp; what includes it links yaml-cpp itself (net, runtime).
