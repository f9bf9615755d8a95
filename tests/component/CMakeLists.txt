delta_add_gtest(runtime_component_tests LABEL component TIMEOUT 300
  SOURCES multiprocess_test.cpp launcher_test.cpp lockstep_test.cpp spinal_link_test.cpp sil_twin_test.cpp supervisor_gating_test.cpp
          safe_stop_test.cpp ik_teleop_test.cpp
  LIBS delta_runtime delta_launch delta_allocation delta_components delta_demo_components delta_ik delta_teleop Eigen3::Eigen)
add_dependencies(runtime_component_tests delta_host delta delta_spinal_emulator delta_sim)
