#pragma once
// What a scenario run returns: its metrics (also in DIR/metrics.json), whether it met its own
// pass condition, and a one-line summary for the console.
#include <string>
#include <vector>

#include "delta/runtime/dds_config.hpp"
#include "scenario/scenario_metrics.hpp"

namespace delta::tools {

struct ScenarioResult {
  std::string name;
  Metrics metrics;
  bool passed = false;
  std::string failure;  // why not passed (empty when passed)
  std::string summary;
};

struct ScenarioOptions {
  unsigned seed = 1;
  bool lockstep = false;        // bringup/sim.yaml in lockstep simulated time (reproducible) instead of real time
  bool container = false;       // lockstep with all components in one process (bringup/sim_container.yaml)
  std::string bringup;          // real time: a bringup file other than bringup/sil_flight.yaml
  bool linear_profile = false;  // stand_up: linear interpolation instead of min-jerk
  // The twin as the robot description says (no per-seed mass, CoG, motor or start-pose spread:
  // twin/perturbation.hpp), as the paper's calibrated robot; the sensor noise still follows the seed.
  bool nominal = false;
  std::string drill;              // drill: PROCESS:FAULT:PHASE (drill_table.hpp)
  bool drill_no_restart = false;  // drill: the bridge required and without restarts
  std::string scene;              // a YAML scene of props for the twin (twin/scene.hpp); "": the scenario's own
  std::string stream;             // joystick_*: a recorded js_event stream (tests/data/joystick/README.md)
  double object_mass_kg = 0.0;    // grasp_flight: the box's mass instead of the scene's (0: the scene's)
  bool record = false;            // every registered topic into OUT/NAME.mcap (session_recording.hpp)
  std::string record_file;        // set by RunScenario when `record`
};

// The environment that tells the twin what the options ask of it (DELTA_SIM_NOMINAL).
inline std::vector<std::string> TwinEnvironment(const ScenarioOptions& opt, std::vector<std::string> more = {}) {
  if (opt.nominal) more.push_back("DELTA_SIM_NOMINAL=1");
  if (!opt.scene.empty()) more.push_back("DELTA_SIM_OBJECTS=" + opt.scene);
  return more;
}

// Flight scenarios (flight_scenarios.cpp): hover, circle, aerial_transform.
ScenarioResult RunHover(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
ScenarioResult RunCircle(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
ScenarioResult RunAerialTransform(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// Manipulation scenarios (manipulation_scenarios.cpp): ee_reach.
ScenarioResult RunEeReach(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// button_push_scenario.cpp, door_open_scenario.cpp: the paper's ground-manipulation experiments.
ScenarioResult RunButtonPush(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
ScenarioResult RunDoorOpen(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
ScenarioResult RunJoystickReach(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
ScenarioResult RunJoystickButton(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
ScenarioResult RunJoystickDoor(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// grasp_flight_scenario.cpp: the paper's grasping flight with the 200 g box.
ScenarioResult RunGraspFlight(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// transport_scenario.cpp: the paper's integrated transport with the magnet and the hand-over.
ScenarioResult RunTransport(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// grasp_mass_sweep.cpp: grasp_flight from 0.2 to 1.6 kg beside the payload analysis.
ScenarioResult RunGraspMassSweep(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// Failsafe scenarios (failsafe_scenarios.cpp): failsafe_mocap_loss.
ScenarioResult RunMocapLoss(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// Ground scenarios (ground_scenarios.cpp): stand_up.
ScenarioResult RunStandUp(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// Rolling scenarios (rolling_scenarios.cpp): roll_straight, roll_circle.
ScenarioResult RunRollStraight(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
ScenarioResult RunRollCircle(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// disturbance_scenario.cpp: pushes while standing.
ScenarioResult RunDisturbance(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// air_ground_scenario.cpp: flight, ground and back.
ScenarioResult RunAirGround(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// drill_scenario.cpp: one cell of the fault-drill matrix (real time).
ScenarioResult RunDrill(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// safe_stop_scenario.cpp: the launcher stopped while hovering lands before it stops.
ScenarioResult RunSafeStop(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt);
// By name; throws runtime::ConfigError naming the available ones for an unknown name.
ScenarioResult RunScenario(const std::string& name, const runtime::DdsConfig& dds, const std::string& out,
                           const ScenarioOptions& opt);

}  // namespace delta::tools
