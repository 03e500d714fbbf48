# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(cellnet VERSION 0.1.0 LANGUAGES C CXX)

# Options are prefixed so that a superbuild can tell ours from others'.
option(CELLNET_WERROR "Treat compiler warnings as errors" OFF)
option(CELLNET_ENABLE_ASAN "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CELLNET_ENABLE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(CELLNET_BUILD_TESTS "Build the test suite" ON)
option(CELLNET_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CELLNET_CCACHE ccache)
if(CELLNET_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${CELLNET_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CELLNET_CCACHE})
endif()

# Everything a user runs lands in bin/, every library and plugin in lib/ (DESIGN.md, build trees).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Debian's multiarch library directory (lib/x86_64-linux-gnu) under every prefix, as Debian's own packages
# are built; the plugins go to its cellnet/ (plugins/CMakeLists.txt).
if(CMAKE_LIBRARY_ARCHITECTURE AND NOT DEFINED CMAKE_INSTALL_LIBDIR)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE} CACHE PATH "Object code libraries (lib/<multiarch>)")
endif()
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# The build tree's programs get the install RUNPATH too. Else CMake pads their empty build RUNPATH with ':' to
# the install one's length, and the loader reads each empty entry as the working directory: `cellnet` run in a
# folder holding a libexpat.so.1 would load it. No program links a library of the build tree (plugins and
# cellnet's own on-demand libraries are opened by path).
set(CMAKE_BUILD_WITH_INSTALL_RPATH ON)

add_library(cellnet_warnings INTERFACE)
target_compile_options(cellnet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion -Wnon-virtual-dtor)
if(CELLNET_WERROR)
  target_compile_options(cellnet_warnings INTERFACE -Werror)
endif()

if(CELLNET_ENABLE_FUZZ)
  # Coverage and sanitizers on everything the fuzz targets reach; the targets add libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CELLNET_ENABLE_ASAN)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(yaml-cpp REQUIRED)
# PNML's XML parser (Debian libexpat1-dev).
find_package(EXPAT REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
# The DDS gate transport of a split cell (ipc) and its benchmark: Debian cyclonedds-dev, idlc from cyclonedds-tools.
find_package(CycloneDDS REQUIRED)

add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ipc/CMakeLists.txt)
  add_subdirectory(ipc)
endif()
if(NOT CELLNET_ENABLE_FUZZ)
  add_subdirectory(plugins)
endif()
if(NOT CELLNET_ENABLE_FUZZ)
  add_subdirectory(tools)
endif()

if(CELLNET_BUILD_TESTS OR CELLNET_ENABLE_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()

# Package config so that an out-of-tree plugin can find_package(cellnet).
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cellnetConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
configure_package_config_file(tools/cmake/cellnetConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/cellnetConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cellnet)
install(EXPORT cellnetTargets NAMESPACE cellnet:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cellnet)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cellnetConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cellnetConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cellnet)

include(tools/cmake/cellnet_package.cmake)
