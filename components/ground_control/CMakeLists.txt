# Ground control building blocks (pure functions of time and state): the stand-up profile and
# the STANDING/VERTICAL vectoring-state switch, the allocation frame; the ground allocator
# component builds on them.
add_library(delta_ground_control STATIC src/stand_up_profile.cpp src/vectoring_state.cpp src/allocation_frame.cpp)
target_include_directories(delta_ground_control PUBLIC include)
target_link_libraries(delta_ground_control PUBLIC Eigen3::Eigen PRIVATE delta_robot_model)

delta_add_gtest(ground_control_tests LABEL unit
  SOURCES test/ground_control_test.cpp
  LIBS delta_ground_control)
