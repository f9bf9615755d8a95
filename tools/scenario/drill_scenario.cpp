// drill: one cell of the fault-drill matrix (README "Fault drills"). In real time
// (bringup/sil_flight.yaml, robot.yaml's restart policies) the stack is brought to PHASE, then
// PROCESS is killed (SIGKILL; the launcher restarts it) or hung for 1 s (SIGSTOP, SIGCONT). The
// expected outcome is the drill table's (drill_table.hpp); the run checks it against the twin's
// ground truth (delta/sim/truth): the robot ends disarmed on the floor or back under control
// (then lands or halts normally), the board and the host agree on the arm state at the end, and
// no rotor pushes above idle for more than 2 s after the touchdown.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <thread>

#include <signal.h>

#include "delta/runtime/topic.hpp"
#include "scenario/drill_table.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/ground_mission.hpp"
#include "scenario/scenario_result.hpp"
#include "scenario/truth_log.hpp"

namespace delta::tools {

namespace {

constexpr double kMaxThrustAfterTouchdownS = 2.0;
constexpr double kHangS = 1.0;

bool InFlight(delta_msg_FlightState s) {
  return s == delta_msg_FS_TAKEOFF || s == delta_msg_FS_HOVER || s == delta_msg_FS_LAND;
}

// Brings the stack to the drill's phase; false with the reason.
bool ReachPhase(ScenarioSession& s, FlightRecorder& rec, DrillPhase phase, std::string* why) {
  auto pump = [&](double t) { rec.Pump(t); };
  Eigen::Vector3d from;
  double yaw = 0;
  switch (phase) {
    case DrillPhase::kTakeoff:
      if (!s.WaitReady(30.0, 1.5, why) || !s.Request(delta_msg_CMD_ARM, {}, why)) return false;
      if (!s.WaitMode(delta_msg_FS_ARM_ON, 5.0, pump)) return *why = "not ARM_ON within 5 s", false;
      if (!s.Request(delta_msg_CMD_TAKEOFF, {}, why)) return false;
      s.RunFor(3.0, [&](double t) { return pump(t), true; });  // mid-climb (7.5 s to 0.8 m)
      break;
    case DrillPhase::kHover:
      if (!TakeOff(s, rec, &from, &yaw, why)) return false;
      s.RunFor(2.0, [&](double t) { return pump(t), true; });
      break;
    case DrillPhase::kLand:
      if (!TakeOff(s, rec, &from, &yaw, why)) return false;
      s.RunFor(1.0, [&](double t) { return pump(t), true; });
      if (!s.Request(delta_msg_CMD_LAND, {}, why)) return false;
      s.RunFor(1.0, [&](double t) { return pump(t), true; });  // 0.3 m down
      break;
    case DrillPhase::kStanding:
      if (!ArmAndStand(s, rec, why)) return false;
      s.RunFor(1.0, [&](double t) { return pump(t), true; });
      break;
    case DrillPhase::kRolling:
      if (!ArmAndStand(s, rec, why) || !s.Request(delta_msg_CMD_ROLL, {0.6}, why)) return false;
      s.RunFor(2.0, [&](double t) { return pump(t), true; });
      break;
  }
  const auto fs = s.mode().flight_state;
  const bool there = IsGroundPhase(phase) ? fs == delta_msg_FS_ARM_ON : InFlight(fs);
  if (!there)
    *why = "not in the drill's phase before the fault: " + std::string(msg::EnumName(fs)) + " (" +
           s.mode().last_transition_reason + ")";
  return there;
}

// What a drill saw after its fault.
struct DrillObservation {
  double reaction_s = NAN, disarmed_after_s = NAN, thrust_after_touchdown_s = NAN;
  std::string outcome = "not reached", reason;
  bool agree = false, on_floor = false;
};

// The stack's run from the fault until it is disarmed or back under control for 3 s (at most
// 30 s): the outcome, the reaction and when the board disarmed.
void ObserveAfterFault(ScenarioSession& s, TruthLog& truth, const std::function<void(double)>& pump,
                       const DrillCell& cell, pid_t pid, DrillObservation& o) {
  const auto fs_before = s.mode().flight_state;
  const auto gm_before = s.mode().ground_mode;
  const double t_fault = s.Since();
  kill(pid, cell.fault == DrillFault::kKill ? SIGKILL : SIGSTOP);
  bool resumed = cell.fault == DrillFault::kKill;
  // A failsafe acted: the supervisor force-landed, the board force-landed (a stale stream, its
  // own failsafe), or on the ground the motors were stopped without a request.
  bool failsafe = false;
  auto failsafe_now = [&] {
    const auto fs = s.mode().flight_state;
    return fs == delta_msg_FS_FORCE_LANDING || truth.last.board_force_landing ||
           (IsGroundPhase(cell.phase) && fs == delta_msg_FS_ARM_OFF);
  };
  double controlled_since = -1;
  bool settled = false;
  s.RunFor(30.0, [&](double t) {
    pump(t);
    if (!resumed && t - t_fault >= kHangS) {
      kill(pid, SIGCONT);
      resumed = true;
    }
    if (!failsafe && failsafe_now()) {
      failsafe = true;
      o.reaction_s = t - t_fault;
    }
    if (std::isnan(o.disarmed_after_s) && truth.seen && !truth.last.board_armed) o.disarmed_after_s = t - t_fault;
    if (!resumed) return true;
    const auto& ms = s.mode();
    // Disarmed as the supervisor says and as the board is.
    if (ms.flight_state == delta_msg_FS_ARM_OFF && ms.board_arm == delta_msg_BOARD_DISARMED && !truth.last.board_armed)
      return settled = true, false;
    // Under control for 3 s: the phase's state (or a landing going on normally), the board armed.
    const bool controlled =
        !failsafe && truth.last.board_armed && ms.board_arm == delta_msg_BOARD_ARMED &&
        (ms.flight_state == fs_before || (cell.phase == DrillPhase::kLand && ms.flight_state == delta_msg_FS_STOP)) &&
        ms.ground_mode == gm_before;
    if (!controlled)
      controlled_since = -1;
    else if (controlled_since < 0)
      controlled_since = t;
    return !(controlled_since > 0 && t - controlled_since >= 3.0 && (settled = true));
  });
  if (settled)
    o.outcome = failsafe ? "safe" : "continues";
  else
    o.outcome = "neither disarmed nor under control 30 s after the fault";
  o.reason = s.mode().last_transition_reason;
}

// A mission that went on ends as a mission does (landed, or halted on its frames); then host and
// board must agree, the robot be on the floor and the thrust back at idle.
void CheckTheEnd(ScenarioSession& s, FlightRecorder& rec, TruthLog& truth, const std::function<void(double)>& pump,
                 const DrillCell& cell, double truth_fault, DrillObservation& o, Metrics& m) {
  // On the ground the motors stop at the fault (safe) or at the halt that ends a mission that
  // went on: the thrust is measured from there.
  double ground_stop = truth_fault;
  if (o.outcome == "continues" && s.mode().flight_state != delta_msg_FS_ARM_OFF) {
    truth.Pump();
    ground_stop = truth.last.t_s;
    std::string end;
    const bool ok = IsGroundPhase(cell.phase)
                        ? s.Request(delta_msg_CMD_HALT, {}, &end) && s.WaitMode(delta_msg_FS_ARM_OFF, 5.0, pump)
                        : Land(s, rec, &end);
    if (!ok) o.outcome = "continued, then did not end disarmed: " + end;
  }
  // Agreement at the end: given the board's ARM_OFF ack a moment to arrive.
  s.RunFor(3.0, [&](double t) {
    pump(t);
    const auto& ms = s.mode();
    o.agree = truth.seen && ms.flight_state == delta_msg_FS_ARM_OFF && ms.board_arm == delta_msg_BOARD_DISARMED &&
              !truth.last.board_armed;
    return !o.agree;
  });
  truth.Pump();
  // On the floor: at rest there after a flight; on the ground the frames may still roll on.
  o.on_floor = IsGroundPhase(cell.phase) ? truth.last_contact_s >= 0 && truth.last.t_s - truth.last_contact_s < 0.5
                                         : truth.on_floor_since_s >= 0;
  m.Set("end_speed_mps", std::hypot(truth.last.v_WB_mps[0], truth.last.v_WB_mps[1], truth.last.v_WB_mps[2]));
  // Touchdown: the start of the final stretch at rest on the floor; on the ground the stop.
  const double touchdown = IsGroundPhase(cell.phase) ? std::max(ground_stop, 0.0) : truth.on_floor_since_s;
  if (o.on_floor) o.thrust_after_touchdown_s = truth.last_thrust_s < touchdown ? 0.0 : truth.last_thrust_s - touchdown;
}

// "" when the drill ended as its table says.
std::string DrillFailure(const DrillObservation& o, bool reached, const std::string& why, const DrillCell& cell,
                         const DrillExpectation& expect, bool no_restart) {
  const std::string expected_outcome(OutcomeName(expect.outcome));
  if (!reached) return "phase not reached: " + why;
  // Without restarts the launcher's safe stop starts the bridge again at once: whether the
  // estimator's 0.5 s IMU timeout fires first (force landing) or the landing it requests comes
  // first (continues, then landed) is a race either way of which ends safe.
  if (no_restart ? o.outcome != "safe" && o.outcome != "continues" : o.outcome != expected_outcome)
    return "outcome '" + o.outcome + "', expected '" + expected_outcome + "' (" + o.reason + ")";
  if (!o.agree) return "host and board disagree at the end (" + o.reason + ")";
  if (!o.on_floor)
    return IsGroundPhase(cell.phase) ? "not on the floor at the end" : "not at rest on the floor at the end";
  if (!(o.thrust_after_touchdown_s <= kMaxThrustAfterTouchdownS))
    return "thrust above idle " + std::to_string(o.thrust_after_touchdown_s) + " s after touchdown";
  if (o.outcome == "safe" && !(o.reaction_s <= expect.max_reaction_s)) {
    return "reaction " + std::to_string(o.reaction_s) + " s, expected within " + std::to_string(expect.max_reaction_s) +
           " s";
  }
  return "";
}

SessionOptions DrillSession(const ScenarioOptions& opt, const DrillCell& cell) {
  if (opt.lockstep)
    throw runtime::ConfigError("drill: real time only (a killed lockstep party would stop the simulated clock)");
  SessionOptions so{opt.seed, 120.0, TwinEnvironment(opt), false, false, opt.bringup, false, {}, "", opt.record_file};
  if (opt.drill_no_restart) {
    // As sil_flight.yaml shipped before the drills: the process required, without restarts; the
    // launcher then shuts down, and its safe stop must still land and disarm.
    if (cell.process != DrillProcess::kBridge)
      throw runtime::ConfigError("--no-restart: only for the bridge (the required process of sil_flight.yaml)");
    so.replacements.push_back(
        {"    required: true\n    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}\n    "
         "overrides: [\"spinal_bridge.device",
         "    required: true\n    overrides: [\"spinal_bridge.device"});
  }
  return so;
}

}  // namespace

ScenarioResult RunDrill(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const DrillCell cell = ParseDrillCell(opt.drill);
  const DrillExpectation expect = ExpectedOutcome(cell);
  std::filesystem::create_directories(out);
  ScenarioResult r;
  r.name = "drill";
  ScenarioSession s(dds, DrillSession(opt, cell));
  runtime::Participant truth_participant(dds, {"delta-drill", ""});
  TruthLog truth(truth_participant);
  FlightRecorder rec(s, out + "/drill.csv");
  const std::function<void(double)> pump = [&](double t) {
    rec.Pump(t);
    truth.Pump();
  };
  std::string why;
  const bool reached = ReachPhase(s, rec, cell.phase, &why);
  auto& m = r.metrics;
  m.Set("scenario", "drill");
  m.Set("drill", DrillName(cell));
  m.Set("expected", std::string(OutcomeName(expect.outcome)));
  DrillObservation o;
  if (reached) {
    truth.Pump();
    const pid_t pid = s.StackProcess(std::string(DrillProcessName(cell.process)));
    if (pid <= 0)
      throw std::runtime_error("drill: process '" + std::string(DrillProcessName(cell.process)) +
                               "' not found under the launcher");
    const double truth_fault = truth.last.t_s;
    ObserveAfterFault(s, truth, pump, cell, pid, o);
    CheckTheEnd(s, rec, truth, pump, cell, truth_fault, o, m);
    const auto& st = s.board_status();
    m.Set("bridge_restarts", static_cast<double>(st.bridge_restarts));
    m.Set("command_gap_s", st.command_gap_s);
  }
  m.Set("reached_phase", reached);
  m.Set("outcome", o.outcome);
  m.Set("reaction_s", o.reaction_s);
  m.Set("board_disarmed_after_s", o.disarmed_after_s);
  m.Set("thrust_above_idle_after_touchdown_s", o.thrust_after_touchdown_s);
  m.Set("host_and_board_agree", o.agree);
  m.Set("on_floor", o.on_floor);
  m.Set("reason", o.reason);
  CommonMetrics(s, rec, m);
  rec.FlushCsv();
  m.Set("plotted", PlotScenario(out, "drill"));
  r.failure = DrillFailure(o, reached, why, cell, expect, opt.drill_no_restart);
  r.passed = r.failure.empty();
  char b[320];
  std::snprintf(b, sizeof b,
                "drill %s: %s (expected %s), reaction %.3f s, board disarmed %.2f s after the fault, thrust %.2f s "
                "after touchdown, agree %s: %s",
                DrillName(cell).c_str(), o.outcome.c_str(), std::string(OutcomeName(expect.outcome)).c_str(),
                o.reaction_s, o.disarmed_after_s, o.thrust_after_touchdown_s, o.agree ? "yes" : "no", o.reason.c_str());
  r.summary = b;
  m.WriteJson(out + "/metrics.json");
  return r;
}

}  // namespace delta::tools
