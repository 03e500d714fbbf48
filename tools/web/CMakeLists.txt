# SPDX-License-Identifier: Apache-2.0
# The live page of `cellnet web`: its own files (page/) and its front-end libraries from npm (package-lock.json,
# installed into node_modules/ by tools/setup.sh), copied into build/share/cellnet/web, where `cellnet web` looks
# beside its bin/, and installed under share/cellnet/web. Nothing is fetched at build or run time.
set(CELLNET_WEB_DIR ${CMAKE_BINARY_DIR}/share/cellnet/web)
set(page_files index.html app.js world.js style.css)
set(library_files
  cytoscape/dist/cytoscape.min.js
  dagre/dist/dagre.min.js
  cytoscape-dagre/cytoscape-dagre.js)
set(outputs)
foreach(f ${page_files})
  add_custom_command(OUTPUT ${CELLNET_WEB_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/page/${f} ${CELLNET_WEB_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page/${f})
  list(APPEND outputs ${CELLNET_WEB_DIR}/${f})
endforeach()
foreach(f ${library_files})
  get_filename_component(name ${f} NAME)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/${f})
  # A checkout without `tools/setup.sh` run has no node_modules: say so at build time, not with a missing file.
  add_custom_command(OUTPUT ${CELLNET_WEB_DIR}/lib/${name}
                     COMMAND ${CMAKE_COMMAND} -DSOURCE=${source} -DDESTINATION=${CELLNET_WEB_DIR}/lib/${name}
                             -P ${CMAKE_CURRENT_SOURCE_DIR}/copy_library.cmake
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${CMAKE_CURRENT_SOURCE_DIR}/copy_library.cmake)
  list(APPEND outputs ${CELLNET_WEB_DIR}/lib/${name})
endforeach()
add_custom_target(cellnet_web_page ALL DEPENDS ${outputs})
install(DIRECTORY ${CELLNET_WEB_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cellnet/web)
