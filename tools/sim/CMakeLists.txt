# The SIL twin: the emulated Spinal board (firmware behaviour behind the real protocol); the
# MuJoCo simulator (delta_sim) will drive it with physics.
add_library(delta_emulated_spinal STATIC emulated_spinal/spinal_emulator.cpp)
target_include_directories(delta_emulated_spinal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_emulated_spinal PUBLIC delta_spinal Eigen3::Eigen)

add_executable(delta_spinal_emulator emulator_main.cpp)
target_link_libraries(delta_spinal_emulator PRIVATE delta_emulated_spinal delta_spinal_bridge)

# The MuJoCo twin (model generated from the robot description).
add_library(delta_twin STATIC twin/mjcf_builder.cpp twin/perturbation.cpp twin/twin.cpp twin/scene.cpp twin/prop_monitor.cpp twin/hand_over.cpp twin/magnet.cpp)
target_include_directories(delta_twin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_twin PUBLIC delta_model mujoco::mujoco Eigen3::Eigen)

add_executable(delta_sim sim_main.cpp)
# delta_components: --host-process runs a bringup process's components inside the simulator.
target_link_libraries(delta_sim PRIVATE delta_twin delta_emulated_spinal delta_spinal_bridge delta_cli_common delta_runtime delta_components)
target_compile_definitions(delta_sim PRIVATE DELTA_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}")
