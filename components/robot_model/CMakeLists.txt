# The robot model: description loading, kinematics, mass properties, wrench map, joint torques,
# ground contact point. No I/O beyond loading the description.
add_library(delta_robot_model STATIC
  src/robot_description.cpp
  src/kinematics.cpp
  src/wrench_map.cpp
  src/joint_torque.cpp
  src/contact.cpp
  src/rolling_jacobian.cpp)
target_include_directories(delta_robot_model PUBLIC include)
target_link_libraries(delta_robot_model PUBLIC Eigen3::Eigen PRIVATE yaml-cpp delta_runtime)

delta_add_gtest(robot_model_tests LABEL unit
  SOURCES test/robot_model_test.cpp test/rolling_jacobian_test.cpp
  LIBS delta_robot_model delta_runtime)
