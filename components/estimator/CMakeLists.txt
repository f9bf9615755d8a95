# Estimator component: IMU + motion capture fusion with latency compensation, shape from servos.
add_library(delta_estimator STATIC src/estimator_component.cpp)
target_include_directories(delta_estimator PUBLIC include)
target_link_libraries(delta_estimator PUBLIC delta_runtime delta_model delta_estimation)
target_compile_definitions(delta_estimator PRIVATE DELTA_DEFAULT_ROBOT="${CMAKE_SOURCE_DIR}/config/robot_delta.yaml")

delta_add_gtest(estimator_tests LABEL unit
  SOURCES test/estimator_component_test.cpp
  LIBS delta_estimator)
