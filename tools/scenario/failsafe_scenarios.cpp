// failsafe_mocap_loss: motion capture stops at 12 s of simulated time while hovering. The
// estimator turns unhealthy, the supervisor force-lands and stops the command stream, the bridge
// sends FORCE_LANDING before the board's own 500 ms failsafe. Metrics: reaction_s (last mocap
// sample -> FORCE_LANDING), board_force_landing_after_s, landed (the board acknowledged ARM_OFF).
#include <cmath>
#include <filesystem>

#include "scenario/flight_mission.hpp"
#include "scenario/scenario_names.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

ScenarioResult RunMocapLoss(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  std::filesystem::create_directories(out);
  ScenarioResult r;
  r.name = "failsafe_mocap_loss";
  ScenarioSession s(dds, {opt.seed,
                          opt.lockstep ? 600.0 : 60.0,
                          TwinEnvironment(opt, {"DELTA_SIM_MOCAP_DROPOUT_S=12"}),
                          opt.lockstep,
                          opt.container,
                          opt.bringup,
                          false,
                          {},
                          "",
                          opt.record_file});
  FlightRecorder rec(s, out + "/failsafe_mocap_loss.csv");
  std::string why;
  Eigen::Vector3d from;
  double yaw = 0;
  double t_force = -1, t_board_landing = -1;
  auto watch = [&](double t) {
    rec.Pump(t);
    const auto& ms = s.mode();
    if (ms.flight_state == delta_msg_FS_FORCE_LANDING && t_force < 0) t_force = t;
    if (s.board_status().force_landing && t_board_landing < 0) t_board_landing = t;
  };
  // Mocap may already be gone before HOVER on a slow machine: the takeoff then fails safe too.
  const bool hovered = TakeOff(s, rec, &from, &yaw, &why);
  bool stopped = false;
  if (hovered) {
    s.RunFor(30.0, [&](double t) {
      watch(t);
      stopped = t_force > 0 && s.mode().flight_state == delta_msg_FS_ARM_OFF;
      return !stopped;
    });
  }
  const std::string reason = s.mode().last_transition_reason;
  // Landed means the board acknowledged ARM_OFF: with mocap gone the estimator's velocity is not
  // evidence of anything.
  bool board_disarmed = false;
  s.RunFor(stopped ? 3.0 : 0.0, [&](double) {
    const auto bs = s.board_status();
    board_disarmed = bs.arm_state_known && !bs.armed;  // ARM_OFF acknowledged, not a FORCE_LANDING ack
    return !board_disarmed;
  });
  const double last_mocap = rec.last_mocap_s();
  const double reaction = t_force > 0 && last_mocap > 0 ? t_force - last_mocap : NAN;
  const double board = t_board_landing > 0 && last_mocap > 0 ? t_board_landing - last_mocap : NAN;
  const bool landed = stopped && board_disarmed;
  auto& m = r.metrics;
  m.Set("scenario", "failsafe_mocap_loss");
  m.Set("hovered_before_loss", hovered);
  m.Set("reaction_s", reaction);
  m.Set("board_force_landing_after_s", board);
  m.Set("landed", landed);
  m.Set("reason", reason);
  CommonMetrics(s, rec, m);
  rec.FlushCsv();
  m.Set("plotted", PlotScenario(out, "failsafe_mocap_loss"));
  m.WriteJson(out + "/metrics.json");
  r.passed = hovered && landed && reaction < 1.0;
  r.failure = !hovered ? why : (!landed ? "not landed: " + reason : (reaction < 1.0 ? "" : "reaction slower than 1 s"));
  char b[256];
  std::snprintf(b, sizeof b,
                "failsafe_mocap_loss: hovered %s, reaction %.3f s (supervisor FORCE_LANDING), board force landing %.3f "
                "s after the last mocap sample, landed %s (%s)",
                hovered ? "true" : "false", reaction, board, landed ? "true" : "false", reason.c_str());
  r.summary = b;
  return r;
}

namespace {

ScenarioResult Dispatch(const std::string& cli_name, const runtime::DdsConfig& dds, const std::string& out,
                        const ScenarioOptions& opt) {
  const std::string name = ScenarioId(cli_name);
  if (name == "hover") return RunHover(dds, out, opt);
  if (name == "circle") return RunCircle(dds, out, opt);
  if (name == "aerial_transform") return RunAerialTransform(dds, out, opt);
  if (name == "failsafe_mocap_loss") return RunMocapLoss(dds, out, opt);
  if (name == "stand_up") return RunStandUp(dds, out, opt);
  if (name == "roll_straight") return RunRollStraight(dds, out, opt);
  if (name == "roll_circle") return RunRollCircle(dds, out, opt);
  if (name == "air_ground") return RunAirGround(dds, out, opt);
  if (name == "disturbance") return RunDisturbance(dds, out, opt);
  if (name == "drill") return RunDrill(dds, out, opt);
  if (name == "safe_stop") return RunSafeStop(dds, out, opt);
  if (name == "ee_reach") return RunEeReach(dds, out, opt);
  if (name == "button_push") return RunButtonPush(dds, out, opt);
  if (name == "door_open") return RunDoorOpen(dds, out, opt);
  if (name == "joystick_reach") return RunJoystickReach(dds, out, opt);
  if (name == "joystick_button") return RunJoystickButton(dds, out, opt);
  if (name == "joystick_door") return RunJoystickDoor(dds, out, opt);
  if (name == "grasp_flight") return RunGraspFlight(dds, out, opt);
  if (name == "grasp_mass_sweep") return RunGraspMassSweep(dds, out, opt);
  if (name == "transport") return RunTransport(dds, out, opt);
  throw runtime::ConfigError("unknown scenario '" + cli_name + "' (available: " + std::string(kScenarioNames) + ")");
}

}  // namespace

ScenarioResult RunScenario(const std::string& name, const runtime::DdsConfig& dds, const std::string& out,
                           const ScenarioOptions& options) {
  ScenarioOptions opt = options;
  if (opt.record) {
    std::filesystem::create_directories(out);
    opt.record_file = out + "/" + ScenarioId(name) + ".mcap";
  }
  ScenarioResult r = Dispatch(name, dds, out, opt);
  if (opt.record) r.metrics.Set("recording", opt.record_file);
  // Every scenario's metrics say whether its mission completed and why not (campaigns read them).
  if (r.metrics.Raw("completed").empty()) r.metrics.Set("completed", r.passed);
  if (!r.passed && r.metrics.Raw("failure").empty())
    r.metrics.Set("failure", r.failure.empty() ? std::string("not passed (no reason given)") : r.failure);
  r.metrics.WriteJson(out + "/metrics.json");
  return r;
}

}  // namespace delta::tools
