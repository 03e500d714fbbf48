# SPDX-License-Identifier: Apache-2.0
# core/ is five libraries, lowest first. Each links only the libraries it may use, and a library's public headers
# are on the include path only of what links it, so an include that breaks the layering fails the build:
#   base  <- net  <- engine    <- runtime
#                 <- analysis  <-
# engine and analysis never use each other; nothing below runtime links ipc, the plugin host or threads' peers.

# One core library: cellnet_NAME (alias cellnet::NAME) from core/NAME/src, headers in core/NAME/include.
function(cellnet_add_core_library name)
  cmake_parse_arguments(arg "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(cellnet_${name} ${arg_SOURCES})
  add_library(cellnet::${name} ALIAS cellnet_${name})
  target_include_directories(cellnet_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(cellnet_${name} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE} $<BUILD_INTERFACE:cellnet_warnings>)
  set_target_properties(cellnet_${name} PROPERTIES OUTPUT_NAME cellnet_${name} EXPORT_NAME ${name})
  install(TARGETS cellnet_${name} EXPORT cellnetTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(base)
add_subdirectory(net)
add_subdirectory(engine)
add_subdirectory(analysis)
# The fuzz tree builds only what its targets reach: the net readers.
if(NOT CELLNET_ENABLE_FUZZ)
  add_subdirectory(runtime)
endif()
