delta_add_gtest(runtime_unit_tests LABEL unit
  SOURCES executor_test.cpp parameters_test.cpp qos_test.cpp bringup_test.cpp thread_policy_test.cpp domain_rule_test.cpp activation_test.cpp external_io_test.cpp
  LIBS delta_components delta_demo_components delta_cli_common delta_launch)
