#include "scenario/demo_ground_section.hpp"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "scenario/demo_recording.hpp"
#include "scenario/demo_tables.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

using report::N;
using report::Row;
using report::Table;

namespace {

// One ground scenario after the other into the report; `all` is whether every one passed.
struct GroundReport {
  std::ostream& r;
  const runtime::DdsConfig& dds;
  const std::string& out;
  unsigned seed;
  bool all = true;

  ScenarioResult Run(const std::string& name, bool linear = false, bool record = false) {
    ScenarioOptions o{seed, true, true, "", linear, true};
    o.record = record;
    ScenarioResult res = RunScenario(name, dds, out + "/" + name + (linear ? "_linear" : ""), o);
    all = all && res.passed;
    return res;
  }
  void Heading(const std::string& title, const std::vector<const ScenarioResult*>& runs) {
    r << "### " << title;
    for (const auto* res : runs) {
      if (!res->passed) r << " — **" << res->name << " FAILED: " << res->failure << "**";
    }
    r << "\n\n";
  }
};

void WriteStandUp(GroundReport& g) {
  std::ostream& r = g.r;
  const auto mj = g.Run("stand_up");
  const auto lin = g.Run("stand_up", true);
  g.Heading("stand_up (minimum-jerk and linear profiles)", {&mj, &lin});
  const auto &a = mj.metrics, &b = lin.metrics;
  Table(
      r,
      {{"stood (min-jerk / linear)", a.Raw("stood") + " / " + b.Raw("stood"), "yes / yes"},
       {"max delay, min-jerk [s]", N(a.Number("max_delay_s")), "~1"},
       {"max delay, linear [s]", N(b.Number("max_delay_s")), "up to 3"},
       {"overshoot min-jerk / linear [rad]", N(a.Number("overshoot_rad")) + " / " + N(b.Number("overshoot_rad")), "-"},
       {"settle after the profile, min-jerk / linear [s]", N(a.Number("settle_s")) + " / " + N(b.Number("settle_s")),
        "-"},
       {"max thrust min-jerk / linear [N]", N(a.Number("max_thrust_N")) + " / " + N(b.Number("max_thrust_N")), "-"}});
  report::Timing(r, a);
  r << "![stand_up](stand_up/stand_up_profile.png) ![stand_up linear](stand_up_linear/stand_up_profile.png)\n\n";
}

void WriteDisturbance(GroundReport& g) {
  std::ostream& r = g.r;
  const auto d = g.Run("disturbance");
  g.Heading("disturbance", {&d});
  const auto& m = d.metrics;
  Table(r, {{"recovered", m.Raw("recovered"), "yes"},
            {"max roll / pitch error [rad]", N(m.Number("max_roll_err_rad")) + " / " + N(m.Number("max_pitch_err_rad")),
             "-"},
            {"mean power at rest [W]", N(m.Number("mean_power_rest_W")), "~100"},
            {"mean power disturbed [W]", N(m.Number("mean_power_W")), "~300 (large disturbance)"}});
  report::Timing(r, m);
  r << "![disturbance](disturbance/disturbance.png)\n\n";
}

void WriteRollStraight(GroundReport& g) {
  std::ostream& r = g.r;
  const auto s = g.Run("roll_straight");
  g.Heading("roll_straight", {&s});
  const auto& m = s.metrics;
  Table(r, {{"speed [m/s]", N(m.Number("speed_mps")), "0.25"},
            {"roll error RMS [rad]", N(m.Number("roll_err_rms_rad")), "~0.1"},
            {"distance [m]", N(m.Number("distance_m")), "-"},
            {"largest distance from the straight line [m]", N(m.Number("off_line_max_m")), "-"},
            {"energy per metre [J/m]", N(m.Number("energy_per_m_J")), "-"},
            {"slip ratio", N(m.Number("slip_ratio")), "-"}});
  report::Timing(r, m);
  r << "![roll_straight](roll_straight/roll_straight.png)\n\n";
}

// Returns the rolling energy per metre, for the comparison with flight.
double WriteRollCircle(GroundReport& g) {
  std::ostream& r = g.r;
  double rolling_energy = NAN;
  const auto c = g.Run("roll_circle");
  g.Heading("roll_circle", {&c});
  const auto& m = c.metrics;
  rolling_energy = m.Number("energy_per_m_J");
  Table(r, {{"path error max [m]", N(m.Number("path_err_max_m")), "<= 0.2"},
            {"roll error max [rad]", N(m.Number("roll_err_max_rad")), "<= 0.4"},
            {"mean power [W]", N(m.Number("mean_power_W")), "~284"},
            {"energy per metre [J/m]", N(m.Number("energy_per_m_J")), "1428"}});
  report::Timing(r, m);
  r << "![roll_circle](roll_circle/roll_circle.png)\n\n";
  return rolling_energy;
}

void WriteButtonPush(GroundReport& g) {
  std::ostream& r = g.r;
  const auto b = g.Run("button_push", false, /*record=*/true);
  g.Heading("button_push (the paper's button: 50 mm at 0.78 m, whole-body IK, scene config/scenes/button_push.yaml)",
            {&b});
  const auto& m = b.metrics;
  Table(r, {{"pressed", m.Raw("pressed"), "yes"},
            {"travel [mm]", N(1e3 * m.Number("max_travel_m")), ">= 3 (stop at 6)"},
            {"end effector off the button's centre when pressed [mm]", N(1e3 * m.Number("press_offset_m")), "<= 25"},
            {"time from the turn to pressed [s]", N(m.Number("time_to_complete_s")), "-"},
            {"largest push on the button [N]", N(m.Number("max_contact_force_N")), "-"},
            {"pitch oscillation [rad]", N(m.Number("max_pitch_osc_rad")), "<= 0.175 (10 deg)"},
            {"friction ratio while manipulating / mu",
             N(m.Number("manipulation_friction_ratio")) + " / " + N(m.Number("friction_mu")), "<= 1"}});
  report::Timing(r, m);
  r << "![button_push](button_push/button_push.png)\n\n";
  report::RecordingLine(r, m, "button_push");
}

void WriteDoorOpen(GroundReport& g) {
  std::ostream& r = g.r;
  const auto d = g.Run("door_open");
  g.Heading(
      "door_open (the paper's sliding door: 7 N over 0.5 m, pushed by turning the whole robot, scene "
      "config/scenes/door_open.yaml)",
      {&d});
  const auto& m = d.metrics;
  r << "Over seed campaigns (containers) the door opens with the robot standing on 68 of seeds 1-72 and 64 of "
       "73-144 (never run before); the others jam the end link against the handle and fall over, lean past the "
       "0.2 rad bound, or fall over at the door's stop (the supervisor's fall failsafe stops the motors); the bar "
       "dragging along the link as the robot turns is what the push fights, so the figure depends on the "
       "handle's friction against the robot, which the paper does not give (README, Manipulation).\n\n";
  Table(r, {{"door travel [m]", N(m.Number("door_travel_m")), ">= 0.5 (its stop)"},
            {"pushing until open [s]", N(m.Number("push_time_s")), "-"},
            {"largest force on the handle [N]", N(m.Number("max_contact_force_N")), "7 to move"},
            {"handle force estimated from the thrusts (the paper's), median / RMS error against the twin's [N]",
             N(m.Number("push_force_est_p50_N")) + " / " + N(m.Number("push_force_est_err_rms_N")), "-"},
            {"commanded yaw acceleration while pushing, median / peak [rad/s^2]",
             N(m.Number("push_yaw_alpha_p50_radps2")) + " / " + N(m.Number("push_yaw_alpha_max_radps2")),
             "about 5 (the paper's)"},
            {"links' plane tilt, least [rad]", N(m.Number("min_plane_tilt_rad")), ">= 1.37 (standing)"},
            {"pitch oscillation [rad]", N(m.Number("max_pitch_osc_rad")), "-"},
            {"friction ratio while manipulating / mu",
             N(m.Number("manipulation_friction_ratio")) + " / " + N(m.Number("friction_mu")), "<= 1"}});
  report::Timing(r, m);
  r << "![door_open](door_open/door_open.png)\n\n![door_push](door_open/door_push.png)\n\n";
}

void WriteJoystickReach(GroundReport& g) {
  std::ostream& r = g.r;
  const auto j = g.Run("joystick_reach");
  g.Heading(
      "joystick_reach (a recorded PS4 stream, tests/data/joystick/ps4_kernel_reach.txt: arm, stand, roll onto an "
      "end link, manipulation, the end effector forward and up)",
      {&j});
  const auto& m = j.metrics;
  Table(r, {{"requests of the stream", m.Raw("requests"), "all accepted"},
            {"pad layout (from the stream's counts)", m.Raw("layout"), "ps4_kernel"},
            {"end effector forward [m]", N(m.Number("ee_forward_m")), "0.10 (2 s at 5 cm/s)"},
            {"end effector up [m]", N(m.Number("ee_up_m")), "0.10"},
            {"links' plane tilt, least [rad]", N(m.Number("min_plane_tilt_rad")), ">= 1.37 (standing)"}});
  report::Timing(r, m);
  r << "![joystick_reach](joystick_reach/joystick_reach.png)\n\n";
}

void WriteJoystickButton(GroundReport& g) {
  std::ostream& r = g.r;
  const auto j = g.Run("joystick_button");
  g.Heading(
      "joystick_button (the button pressed through a recorded PS4 stream, "
      "tests/data/joystick/ps4_kernel_button.txt)",
      {&j});
  const auto& m = j.metrics;
  Table(r, {{"requests of the stream", m.Raw("requests"), "all accepted"},
            {"pressed", m.Raw("pressed"), "yes"},
            {"travel [mm]", N(1e3 * m.Number("max_travel_m")), ">= 3 (stop at 6)"},
            {"links' plane tilt, least [rad]", N(m.Number("min_plane_tilt_rad")), ">= 1.37 (standing)"}});
  report::Timing(r, m);
  r << "![joystick_button](joystick_button/joystick_button.png)\n\n";
}

void WriteJoystickDoor(GroundReport& g) {
  std::ostream& r = g.r;
  const auto j = g.Run("joystick_door");
  g.Heading("joystick_door (the door opened through a recorded PS4 stream, tests/data/joystick/ps4_kernel_door.txt)",
            {&j});
  const auto& m = j.metrics;
  r << "Over seeds 1-144 the stream opens the door with the robot standing on 141 (README, Manipulation).\n\n";
  Table(r, {{"requests of the stream", m.Raw("requests"), "all accepted"},
            {"door travel [m]", N(m.Number("door_travel_m")), ">= 0.5 (its stop)"},
            {"commanded yaw acceleration while pushing, median / peak [rad/s^2]",
             N(m.Number("push_yaw_alpha_p50_radps2")) + " / " + N(m.Number("push_yaw_alpha_max_radps2")),
             "about 5 (the paper's)"},
            {"links' plane tilt, least [rad]", N(m.Number("min_plane_tilt_rad")), ">= 1.37 (standing)"}});
  report::Timing(r, m);
  r << "![joystick_door](joystick_door/joystick_door.png)\n\n";
  r << "![joystick_door push](joystick_door/door_push.png)\n\n";
}

void WriteAirGround(GroundReport& g) {
  std::ostream& r = g.r;
  const auto a = g.Run("air_ground");
  g.Heading("air_ground", {&a});
  const auto& m = a.metrics;
  Table(r, {{"completed", m.Raw("completed"), "-"},
            {"mode sequence", m.Raw("mode_sequence"), "-"},
            {"hand-overs (largest thrust step in the second after)", m.Raw("handovers"), "no jump"}});
  report::Timing(r, m);
  r << "![air_ground](air_ground/air_ground.png)\n\n";
}

// The paper's energy comparison: circle flight against circle rolling, per metre.
bool WriteEnergyComparison(std::ostream& r, const std::string& out, double circle_energy_per_m_J,
                           double rolling_energy) {
  const double ratio = circle_energy_per_m_J / rolling_energy;
  r << "### Energy: flying against rolling\n\n";
  Table(r, {{"circle flight [J/m]", N(circle_energy_per_m_J), "5438"},
            {"circle rolling [J/m]", N(rolling_energy), "1428"},
            {"air_to_ground_energy_ratio", N(ratio), "3.8"}});
  const nlohmann::json e = {{"circle_flight_energy_per_m_J", circle_energy_per_m_J},
                            {"circle_rolling_energy_per_m_J", rolling_energy},
                            {"air_to_ground_energy_ratio", ratio}};
  std::ofstream(out + "/energy.json") << e.dump(2) << "\n";
  return ratio >= 3.8;
}

}  // namespace

bool WriteGroundSection(std::ostream& r, const runtime::DdsConfig& dds, const std::string& out, unsigned seed,
                        double circle_energy_per_m_J) {
  r << "\n## Ground experiments in the SIL twin\n\n"
    << "Each is `delta scenario run <name> --container` in lockstep: the flight stack plus the ground allocator, here "
    << "inside the simulator's process (`bringup/sim_ground_container.yaml`; the same seed gives the same metrics with "
    << "one process per component, `bringup/sim_ground.yaml`, as the scenario tests check); the robot lies on its "
       "frames in the standard shape, is armed and `stand` hands the "
    << "board to the ground allocator; `roll W_PITCH [W_YAW]`, `down` and `fly` follow, as `delta cmd` sends them. The "
    << "rolling runs have no position feedback, as in the paper. Power is the twin's momentum-theory rotor model on "
       "the "
    << "commanded thrusts; at the small thrusts of standing and rolling it is far below the paper's measured "
       "electrical "
    << "power (idle losses of real motors and ESCs are not modelled), so absolute watts are not comparable, ratios "
       "are.\n\n";
  GroundReport g{r, dds, out, seed};
  WriteStandUp(g);
  WriteDisturbance(g);
  WriteRollStraight(g);
  const double rolling_energy = WriteRollCircle(g);
  WriteAirGround(g);
  WriteButtonPush(g);
  WriteDoorOpen(g);
  WriteJoystickReach(g);
  WriteJoystickButton(g);
  WriteJoystickDoor(g);
  const bool ratio_ok = WriteEnergyComparison(r, out, circle_energy_per_m_J, rolling_energy);
  return g.all && ratio_ok;
}

}  // namespace delta::tools
