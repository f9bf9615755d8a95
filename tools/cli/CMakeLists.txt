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
  bench_fuzz.cpp
  scenario/scenario_metrics.cpp
  scenario/scenario_session.cpp
  scenario/realtime_backend.cpp
  scenario/lockstep_backend.cpp
  scenario/flight_recorder.cpp
  scenario/envelope_monitor.cpp
  scenario/campaign.cpp
  scenario/drill_scenario.cpp
  scenario/drill_matrix.cpp
  scenario/safe_stop_scenario.cpp
  scenario/flight_mission.cpp
  scenario/flight_scenarios.cpp
  scenario/failsafe_scenarios.cpp
  scenario/ground_scenarios.cpp
  scenario/ground_mission.cpp
  scenario/rolling_scenarios.cpp
  scenario/air_ground_scenario.cpp
  scenario/disturbance_scenario.cpp
  scenario/demo_flight_section.cpp
  scenario/demo_ground_section.cpp
  message_printer.cpp)
target_include_directories(delta PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta PRIVATE delta_cli_common delta_launch delta_runtime delta_components delta_analysis delta_spinal delta_model delta_control nlohmann_json::nlohmann_json)
target_compile_definitions(delta PRIVATE DELTA_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}")
