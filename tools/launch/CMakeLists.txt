add_library(delta_launch STATIC launcher.cpp child.cpp safe_stop.cpp systemd_units.cpp private_bringup.cpp)
target_include_directories(delta_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_launch PUBLIC delta_runtime)
