# The simulated world the devices' simulation backends share (parts, the mobile robot's pose).
add_library(cellnet_sim_world STATIC src/world.cpp)
target_include_directories(cellnet_sim_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cellnet_sim_world PUBLIC cellnet::plugin_sdk Threads::Threads PRIVATE cellnet::ipc rt cellnet_warnings)
