# SPDX-License-Identifier: Apache-2.0
# One folder per plugin library: sdk/ (what an author links), host/ (the loader the runtime uses), the devices.
add_subdirectory(sdk)
add_subdirectory(host)
add_subdirectory(sim)
add_subdirectory(robot_language)
add_subdirectory(hand)
add_subdirectory(arm)
add_subdirectory(machine)
add_subdirectory(mobile)
add_subdirectory(vision)
