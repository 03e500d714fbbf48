# SPDX-License-Identifier: Apache-2.0
# Copies one front-end library out of tools/web/node_modules, or fails with what to run.
if(NOT EXISTS "${SOURCE}")
  message(FATAL_ERROR "${SOURCE} is missing: run tools/setup.sh (it installs tools/web's npm packages from "
                      "package-lock.json)")
endif()
configure_file("${SOURCE}" "${DESTINATION}" COPYONLY)
