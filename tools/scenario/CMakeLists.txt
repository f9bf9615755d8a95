# The scenario engine: the paper's experiments in the SIL twin (missions, recorders, metrics,
# campaigns, fault drills, the demo's sections), as a library that the CLI (`delta scenario`,
# `delta demo`) and the scenario tests both call.
add_library(delta_scenario STATIC
  air_ground_scenario.cpp
  button_push_scenario.cpp
  campaign.cpp
  demo_aerial_section.cpp
  demo_flight_section.cpp
  demo_ground_section.cpp
  demo_recording.cpp
  disturbance_scenario.cpp
  door_open_scenario.cpp
  door_push_log.cpp
  drill_matrix.cpp
  drill_scenario.cpp
  envelope_monitor.cpp
  failsafe_scenarios.cpp
  flight_mission.cpp
  flight_recorder.cpp
  flight_scenarios.cpp
  grasp_flight_scenario.cpp
  reference_stream.cpp
  scene_prop.cpp
  phase_timer.cpp
  transport_mission.cpp
  transport_scenario.cpp
  grasp_mass_sweep.cpp
  joystick_prop_scenarios.cpp
  joystick_reach_scenario.cpp
  ground_mission.cpp
  ground_scenarios.cpp
  lockstep_backend.cpp
  realtime_backend.cpp
  rolling_scenarios.cpp
  manipulation_mission.cpp
  manipulation_scenarios.cpp
  mode_request.cpp
  pad_player.cpp
  safe_stop_scenario.cpp
  scenario_metrics.cpp
  scenario_session.cpp
  session_recording.cpp
)
target_include_directories(delta_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(delta_scenario PUBLIC delta_cli_common delta_launch delta_runtime delta_analysis delta_spinal
  delta_model delta_control delta_ik delta_teleop delta_recording nlohmann_json::nlohmann_json)
