# SPDX-License-Identifier: Apache-2.0
# What the install tree holds besides the targets (the nets, cell files and their data, as examples under
# share/cellnet), and the Debian package CPack makes of it (tools/package.sh: cpack -G DEB).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/nets ${PROJECT_SOURCE_DIR}/configs DESTINATION ${CMAKE_INSTALL_DATADIR}/cellnet)

# `install` (and cpack, which runs it) packs what is built and builds nothing first: tools/package.sh builds the
# tree itself, and the package test must not start a build of every test and benchmark inside a test run.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(CPACK_PACKAGE_NAME cellnet)
set(CPACK_PACKAGE_VENDOR cellnet)
set(CPACK_PACKAGE_CONTACT "cellnet maintainers <cellnet@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "supervisory controller for multi-robot work cells programmed as Petri nets")
set(CPACK_PACKAGE_DESCRIPTION
    "cellnet runs a robot work cell's coordination task as a condition-event net: the command line, the device plugins, the plugin SDK headers and CMake package, the example nets and cell files, man pages and shell completions.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The run-time dependencies are read off the binary and the plugins (dpkg-shlibdeps); what the installed CMake
# package's find_dependency calls need to build an out-of-tree plugin is recommended, so apt brings it along.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "cmake, g++, libyaml-cpp-dev, libexpat1-dev, nlohmann-json3-dev")
include(CPack)
