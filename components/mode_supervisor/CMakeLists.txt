# Mode supervisor: flight state machine, gating of the board command, failsafes.
add_library(delta_mode_supervisor STATIC src/mode_supervisor_component.cpp)
target_include_directories(delta_mode_supervisor PUBLIC include)
target_link_libraries(delta_mode_supervisor PUBLIC delta_runtime delta_supervision delta_model Eigen3::Eigen)
target_compile_definitions(delta_mode_supervisor PRIVATE DELTA_DEFAULT_ROBOT="${CMAKE_SOURCE_DIR}/config/robot_delta.yaml")
