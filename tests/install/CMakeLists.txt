# SPDX-License-Identifier: Apache-2.0
# cellnet as installed and run by a service manager: where plugins are found, the .deb, the systemd unit and the
# sd_notify messages. They drive build/bin/cellnet as a user (or systemd) does.
cellnet_add_test_binary(test_install install nlohmann_json::nlohmann_json)
add_dependencies(test_install cellnet cellnet_timer)

# The .deb of tools/package.sh, unpacked and used (not under the sanitizers: it packages the main tree).
if(NOT CELLNET_ENABLE_ASAN)
  add_test(NAME install.DebPackageUnpackedRunsTheCarryingCellAndBuildsAPlugin
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/deb-package)
  set_tests_properties(install.DebPackageUnpackedRunsTheCarryingCellAndBuildsAPlugin PROPERTIES LABELS install
                       TIMEOUT 900)
endif()

# No built program or library searches the working directory for libraries (its RUNPATH).
add_test(NAME install.BuiltProgramsDoNotLoadLibrariesFromTheWorkingDirectory
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runpath.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/runpath)
set_tests_properties(install.BuiltProgramsDoNotLoadLibrariesFromTheWorkingDirectory PROPERTIES LABELS install
                     TIMEOUT 120)

# The systemd unit template, checked by systemd-analyze verify (skipped where that is not installed).
add_test(NAME install.SystemdUnitVerifies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_unit.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/systemd-unit)
set_tests_properties(install.SystemdUnitVerifies PROPERTIES LABELS install SKIP_RETURN_CODE 77 TIMEOUT 120)

# The licence line in every tracked source file (skipped outside a git checkout).
add_test(NAME install.EverySourceFileCarriesAnSpdxLine
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spdx_headers.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(install.EverySourceFileCarriesAnSpdxLine PROPERTIES LABELS install SKIP_RETURN_CODE 77
                     TIMEOUT 120)
