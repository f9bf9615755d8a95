# Design analyses of the paper (delta analyze <name>): library used by the delta CLI.
add_library(delta_analysis STATIC src/alloc_bench.cpp src/tilt_design.cpp src/joint_torque.cpp src/payload.cpp src/ee_force.cpp src/ik_bench.cpp src/metrics_writer.cpp)
target_include_directories(delta_analysis PUBLIC include)
target_link_libraries(delta_analysis PUBLIC delta_allocation delta_ik delta_model nlohmann_json::nlohmann_json PRIVATE NLopt::nlopt)

delta_add_gtest(analysis_tests LABEL unit TIMEOUT 180
  SOURCES test/analyses_test.cpp
  LIBS delta_analysis)
