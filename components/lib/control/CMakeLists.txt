# Control laws, pure functions of state, reference and model: the flight PID law and its
# envelope, the ground attitude law about the contact, the stand-up profile, the STANDING/VERTICAL
# vectoring-state switch, the ground allocation frame, the thrust gate of a turning gimbal.
add_library(delta_control STATIC
  src/flight_control.cpp
  src/flight_envelope.cpp
  src/ground_attitude_control.cpp
  src/stand_up_profile.cpp
  src/vectoring_state.cpp
  src/outward_range.cpp
  src/transit_gate.cpp
  src/allocation_frame.cpp)
target_include_directories(delta_control PUBLIC include)
target_link_libraries(delta_control PUBLIC Eigen3::Eigen delta_model)

delta_add_gtest(control_tests LABEL unit
  SOURCES test/flight_control_test.cpp test/flight_envelope_test.cpp test/ground_control_test.cpp test/ground_attitude_control_test.cpp
  LIBS delta_control)
