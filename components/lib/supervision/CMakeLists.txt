# Supervision: the flight state machine, the ground mode machine, the command blend, touchdown
# detection, the pre-arm checks, the grasp of the end links, the magnet, the board's arm state, and the core that decides the board
# command from them (Supervisor). They speak the IDL's data types (the
# mode and board enums, the state messages) but never DDS, the runtime or a clock: time is an
# argument.
add_library(delta_supervision STATIC
  src/flight_state_machine.cpp
  src/ground_mode_machine.cpp
  src/command_blend.cpp
  src/touchdown_detector.cpp
  src/pre_arm_checks.cpp
  src/supervisor.cpp
  src/supervisor_outputs.cpp
  src/supervisor_requests.cpp
  src/supervisor_manipulation.cpp
  src/grasp_monitor.cpp
  src/supervisor_grasp.cpp
  src/magnet_switch.cpp
  src/supervisor_magnet.cpp)
target_include_directories(delta_supervision PUBLIC include)
target_link_libraries(delta_supervision PUBLIC delta_msgs delta_control delta_model delta_allocation Eigen3::Eigen)

delta_add_gtest(supervision_tests LABEL unit
  SOURCES test/flight_state_machine_test.cpp test/ground_mode_machine_test.cpp test/touchdown_detector_test.cpp test/pre_arm_checks_test.cpp test/supervisor_test.cpp test/supervisor_grasp_test.cpp test/grasp_monitor_test.cpp
  LIBS delta_supervision)
