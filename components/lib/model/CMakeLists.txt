# The robot model: description loading, kinematics, mass properties, the rotor geometry and the
# wrench map (the one home of the effectiveness model), joint torques, the ground contact point,
# the rolling Jacobian, the end links' grasp gap, the end effector and its magnet, the force exerted at a point. No I/O beyond loading the description.
add_library(delta_model STATIC
  src/robot_description.cpp
  src/kinematics.cpp
  src/rotor_geometry.cpp
  src/wrench_map.cpp
  src/joint_torque.cpp
  src/contact.cpp
  src/rolling_jacobian.cpp
  src/grasp_geometry.cpp
  src/end_effector.cpp
  src/exerted_force.cpp)
target_include_directories(delta_model PUBLIC include)
target_link_libraries(delta_model PUBLIC Eigen3::Eigen delta_core PRIVATE yaml-cpp)

delta_add_gtest(model_tests LABEL unit
  SOURCES test/robot_model_test.cpp test/rolling_jacobian_test.cpp test/grasp_geometry_test.cpp test/exerted_force_test.cpp
  LIBS delta_model)
