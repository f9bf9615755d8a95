# Ground control building blocks (pure functions of time and state): the stand-up profile and
# the STANDING/VERTICAL vectoring-state switch, the pivot roll; the ground allocator component builds on them.
add_library(delta_ground_control STATIC src/stand_up_profile.cpp src/vectoring_state.cpp src/pivot_roll.cpp)
target_include_directories(delta_ground_control PUBLIC include)

delta_add_gtest(ground_control_tests LABEL unit
  SOURCES test/ground_control_test.cpp
  LIBS delta_ground_control)
