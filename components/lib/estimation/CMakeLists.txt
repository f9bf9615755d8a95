# Estimation: the IMU + motion-capture pose filter.
add_library(delta_estimation STATIC src/pose_filter.cpp)
target_include_directories(delta_estimation PUBLIC include)
target_link_libraries(delta_estimation PUBLIC Eigen3::Eigen)

delta_add_gtest(estimation_tests LABEL unit
  SOURCES test/pose_filter_test.cpp
  LIBS delta_estimation)
