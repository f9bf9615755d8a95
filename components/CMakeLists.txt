# Headers shared by the component adapters (no library of their own).
add_library(delta_component_support INTERFACE)
target_include_directories(delta_component_support INTERFACE include)

# The pure libraries (lib/), then the components that adapt them to ports and parameters.
add_subdirectory(lib)
add_subdirectory(demo)
add_subdirectory(spinal_bridge)
add_subdirectory(flight_allocator)
add_subdirectory(estimator)
add_subdirectory(mode_supervisor)
add_subdirectory(ground_allocator)
add_subdirectory(ik_teleop)

# Every component type a host process can instantiate.
add_library(delta_components STATIC register_all.cpp)
target_include_directories(delta_components PUBLIC include)
target_link_libraries(delta_components PUBLIC delta_runtime PRIVATE delta_demo_components delta_spinal_bridge delta_flight_allocator delta_estimator delta_mode_supervisor delta_ground_allocator delta_ik_teleop)
