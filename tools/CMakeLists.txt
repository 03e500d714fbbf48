# SPDX-License-Identifier: Apache-2.0
add_subdirectory(cellnet)
add_subdirectory(web)

# Man pages, generated at build time from the program's own help text (tools/man_pages.sh): cellnet.1 and
# cellnet-VERB.1 in build/share/man/man1, installed under share/man/man1.
set(CELLNET_MAN_DIR ${CMAKE_BINARY_DIR}/share/man/man1)
add_custom_command(OUTPUT ${CELLNET_MAN_DIR}/cellnet.1
                   COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/man_pages.sh $<TARGET_FILE:cellnet> ${CELLNET_MAN_DIR}
                   DEPENDS cellnet ${CMAKE_CURRENT_SOURCE_DIR}/man_pages.sh
                   COMMENT "Writing the man pages from cellnet's help text")
add_custom_target(cellnet_man_pages ALL DEPENDS ${CELLNET_MAN_DIR}/cellnet.1)
install(DIRECTORY ${CELLNET_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")

# Bash completion, where bash-completion loads it on demand.
install(FILES completion/cellnet.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME cellnet)
# zsh completion (it runs the bash one through bashcompinit), where Debian's zsh looks.
install(FILES completion/_cellnet DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/vendor-completions)

# The systemd unit template cellnet@.service, for the Debian package's /usr/bin/cellnet (tools/package.sh).
install(FILES systemd/cellnet@.service DESTINATION lib/systemd/system)

# JSON Schemas of the net and cell files, for editors with a YAML language server (README.md, "Schemas").
install(FILES schema/net.schema.json schema/cell.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/cellnet/schema)
