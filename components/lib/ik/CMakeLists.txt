# Whole-body inverse kinematics: the planar chain of the links, the ground IK with the rolling
# contact (damped least squares with joint and arc bounds), the end effector in flight.
add_library(delta_ik STATIC src/planar_chain.cpp src/ground_ik.cpp src/ground_ik_slsqp.cpp src/manipulation_planner.cpp)
target_include_directories(delta_ik PUBLIC include)
target_link_libraries(delta_ik PUBLIC Eigen3::Eigen delta_core delta_model PRIVATE NLopt::nlopt)

delta_add_gtest(ik_tests LABEL unit
  SOURCES test/ground_ik_test.cpp test/manipulation_planner_test.cpp
  LIBS delta_ik)
