add_executable(delta
  main.cpp
  cmd_launch.cpp
  cmd_topic.cpp
  cmd_component.cpp
  cmd_param.cpp
  cmd_bench.cpp
  cmd_demo.cpp
  cmd_analyze.cpp
  cmd_spinal.cpp
  cmd_cmd.cpp
  cmd_scenario.cpp
  cmd_teleop.cpp
  cmd_ee.cpp
  cmd_record.cpp
  cmd_replay.cpp
  cmd_security.cpp
  topic_types.cpp
  bench_fuzz.cpp
  bench_replay.cpp
  message_printer.cpp)
target_include_directories(delta PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta PRIVATE delta_teleop delta_recording delta_security delta_scenario delta_cli_common delta_launch delta_runtime delta_components delta_analysis delta_spinal delta_model delta_control nlohmann_json::nlohmann_json)
