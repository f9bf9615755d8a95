# Estimation: the IMU + motion-capture pose filter, the state at the CoG and the contact point in
# the world.
add_library(delta_estimation STATIC src/pose_filter.cpp src/cog_state.cpp)
target_include_directories(delta_estimation PUBLIC include)
target_link_libraries(delta_estimation PUBLIC Eigen3::Eigen delta_core delta_model)

delta_add_gtest(estimation_tests LABEL unit
  SOURCES test/pose_filter_test.cpp test/cog_state_test.cpp
  LIBS delta_estimation)
