# Mode supervisor: flight state machine, gating of the board command, failsafes.
add_library(delta_mode_supervisor STATIC src/flight_state_machine.cpp src/ground_mode_machine.cpp src/command_blend.cpp src/touchdown_detector.cpp src/pre_arm_checks.cpp src/mode_supervisor_component.cpp)
target_include_directories(delta_mode_supervisor PUBLIC include)
target_link_libraries(delta_mode_supervisor PUBLIC delta_runtime delta_robot_model delta_ground_control Eigen3::Eigen)
target_compile_definitions(delta_mode_supervisor PRIVATE DELTA_DEFAULT_ROBOT="${CMAKE_SOURCE_DIR}/config/robot_delta.yaml")

delta_add_gtest(mode_supervisor_tests LABEL unit
  SOURCES test/flight_state_machine_test.cpp test/ground_mode_machine_test.cpp test/touchdown_detector_test.cpp test/pre_arm_checks_test.cpp
  LIBS delta_mode_supervisor)
