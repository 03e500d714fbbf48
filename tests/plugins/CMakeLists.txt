# One folder per plugin library, and host/ for the loader that the runtime uses.
add_subdirectory(host)
add_subdirectory(sim)
add_subdirectory(robot_language)
add_subdirectory(hand)
add_subdirectory(arm)
add_subdirectory(machine)
add_subdirectory(mobile)
add_subdirectory(vision)
