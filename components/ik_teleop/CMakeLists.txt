# IK/teleop component: end-effector targets and sticks -> whole-body IK setpoints for the supervisor.
add_library(delta_ik_teleop STATIC src/ik_teleop_component.cpp)
target_include_directories(delta_ik_teleop PUBLIC include)
target_link_libraries(delta_ik_teleop PUBLIC delta_runtime delta_ik delta_model)
target_compile_definitions(delta_ik_teleop PRIVATE DELTA_DEFAULT_ROBOT="${CMAKE_SOURCE_DIR}/config/robot_delta.yaml")
