// air_ground (lockstep, bringup/sim_ground.yaml or sim_ground_container.yaml): the paper's transport sequence end to
// end through the supervisor: take off, hover, land; arm, stand up, roll 2 m, stop, lie down, fly (take off from lying,
// the ground allocator handing over to the flight allocator), hover, land. Metrics: completed, mode_sequence (every
// flight state / ground mode the supervisor reported), the hand-overs to an allocator with the largest thrust step
// after each (max_thrust_jump_N).
#include <cmath>
#include <cstdio>

#include "delta/msg/reflect.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/ground_mission.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

namespace {

using RunFor = std::function<void(double seconds, const std::function<bool()>& until)>;

// Stand up, roll 2 m, stop, lie down: false with the step and why when one of them fails.
bool StandRollDown(ScenarioSession& s, const RunFor& run, std::string& step, std::string& why, double& rolled) {
  step = "stand";
  if (!s.Request(delta_msg_CMD_STAND, {}, &why)) return false;
  run(6.0, {});
  if (std::abs(PlaneTilt(s.robot_state()) - M_PI / 2) > 0.2) return why = "not standing 6 s after stand", false;
  step = "roll";
  if (!s.Request(delta_msg_CMD_ROLL, {0.65, 0.0}, &why)) return false;
  const Eigen::Vector2d p0(s.robot_state().p_WC_m[0], s.robot_state().p_WC_m[1]);
  auto from_start = [&] { return (Eigen::Vector2d(s.robot_state().p_WC_m[0], s.robot_state().p_WC_m[1]) - p0).norm(); };
  run(15.0, [&] { return from_start() >= 2.0; });
  rolled = from_start();
  if (rolled < 2.0) return why = "rolled only " + std::to_string(rolled) + " m in 15 s", false;
  if (!s.Request(delta_msg_CMD_ROLL, {0.0, 0.0}, &why)) return false;
  run(2.0, {});
  step = "down";
  if (!s.Request(delta_msg_CMD_DOWN, {}, &why)) return false;
  run(6.5, {});
  if (PlaneTilt(s.robot_state()) > 0.1)
    return why = "not lying 6.5 s after down (plane at " + std::to_string(PlaneTilt(s.robot_state())) + " rad)", false;
  return true;
}

// Every allocator hand-over with its largest thrust step; returns the largest of all.
double SetHandoverMetrics(const FlightRecorder& rec, Metrics& m, size_t* count) {
  std::vector<double> jumps;
  std::vector<std::string> handovers;
  double max_jump = 0.0;
  for (const auto& h : rec.handovers()) {
    jumps.push_back(h.max_step_N);
    max_jump = std::max(max_jump, h.max_step_N);
    char b[120];
    std::snprintf(b, sizeof b, "%s -> %s at %.2f s: %.2f N", std::string(msg::EnumName(h.from)).c_str(),
                  std::string(msg::EnumName(h.to)).c_str(), h.t_s, h.max_step_N);
    handovers.push_back(b);
  }
  m.Set("handovers", handovers);
  m.Set("max_thrust_jump_N", jumps);
  m.Set("max_thrust_jump_max_N", max_jump);
  *count = handovers.size();
  return max_jump;
}

}  // namespace

ScenarioResult RunAirGround(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  GroundRun g(dds, out, "air_ground", opt);
  ScenarioSession& s = g.session;
  FlightRecorder& rec = g.recorder;
  ScenarioResult& r = g.result;
  std::vector<std::string> modes;
  auto pump = [&](double t) {
    rec.Pump(t);
    const auto& m = s.mode();
    const std::string name(m.ground_mode != delta_msg_GM_FLYING ? msg::EnumName(m.ground_mode)
                                                                : msg::EnumName(m.flight_state));
    if (modes.empty() || modes.back() != name) modes.push_back(name);
  };
  const RunFor run = [&](double seconds, const std::function<bool()>& until) {
    s.RunFor(seconds, [&](double t) {
      pump(t);
      return !(until && until());
    });
  };
  auto wait_flight = [&](delta_msg_FlightState want, double timeout) { return s.WaitMode(want, timeout, pump); };
  std::string why, step;
  auto fly_and_land = [&](delta_msg_ModeCommandKind start) {
    step = start == delta_msg_CMD_FLY ? "fly from lying" : "take off";
    if (!s.Request(start, {}, &why)) return false;
    if (!wait_flight(delta_msg_FS_HOVER, 25.0))
      return why = "not HOVER within 25 s (" + std::string(s.mode().last_transition_reason) + ")", false;
    run(3.0, {});
    step = "land";
    if (!s.Request(delta_msg_CMD_LAND, {}, &why)) return false;
    if (!wait_flight(delta_msg_FS_ARM_OFF, 25.0)) return why = "not landed (ARM_OFF) within 25 s", false;
    return s.WaitBoardDisarmed(2.0, &why, pump);
  };
  auto arm = [&] {
    step = "arm";
    if (!s.Request(delta_msg_CMD_ARM, {}, &why)) return false;
    if (!wait_flight(delta_msg_FS_ARM_ON, 5.0)) return why = "not ARM_ON within 5 s", false;
    return true;
  };
  double rolled = 0.0;
  const bool completed = [&] {
    step = "ready";
    if (!s.WaitReady(60.0, 1.5, &why)) return false;
    if (!arm() || !fly_and_land(delta_msg_CMD_TAKEOFF)) return false;
    run(1.0, {});
    if (!arm() || !StandRollDown(s, run, step, why, rolled)) return false;
    return fly_and_land(delta_msg_CMD_FLY);
  }();
  auto& m = r.metrics;
  m.Set("scenario", "air_ground");
  m.Set("completed", completed);
  if (!completed) m.Set("failure", step + ": " + why);
  m.Set("mode_sequence", modes);
  size_t handovers = 0;
  const double max_jump = SetHandoverMetrics(rec, m, &handovers);
  m.Set("rolled_m", rolled);
  g.Finish();
  r.passed = completed;
  r.failure = completed ? "" : step + ": " + why;
  char b[200];
  std::snprintf(b, sizeof b, "air_ground: %s, %zu modes, %zu hand-overs, largest thrust step %.2f N, rolled %.2f m",
                completed ? "completed" : "FAILED", modes.size(), handovers, max_jump, rolled);
  r.summary = b;
  return r;
}

}  // namespace delta::tools
