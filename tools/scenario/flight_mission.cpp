#include "scenario/flight_mission.hpp"

#include <cstdlib>

#include <Eigen/Geometry>

#include "tool_paths.hpp"

namespace delta::tools {

bool TakeOff(ScenarioSession& s, FlightRecorder& rec, Eigen::Vector3d* from, double* yaw, std::string* why) {
  auto pump = [&](double t) { rec.Pump(t); };
  // The twin starts 0.6 m up and settles on the ground first.
  if (!s.WaitReady(30.0, 1.5, why)) return false;
  const auto& st = s.robot_state();
  *from = Eigen::Vector3d(st.p_WC_m[0], st.p_WC_m[1], st.p_WC_m[2]);
  const Eigen::Quaterniond q(st.q_WC[0], st.q_WC[1], st.q_WC[2], st.q_WC[3]);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  *yaw = std::atan2(R(1, 0), R(0, 0));
  rec.SetReference({*from + Eigen::Vector3d(0, 0, 0.8), *yaw});
  if (!s.Request(delta_msg_CMD_ARM, {}, why)) return false;
  if (!s.WaitMode(delta_msg_FS_ARM_ON, 5.0, pump)) {
    *why = "not ARM_ON within 5 s: " + std::string(s.mode().last_transition_reason);
    return false;
  }
  if (!s.Request(delta_msg_CMD_TAKEOFF, {}, why)) return false;
  if (!s.WaitMode(delta_msg_FS_HOVER, 25.0, pump)) {
    *why = "not HOVER within 25 s of takeoff: " + std::string(s.mode().last_transition_reason);
    return false;
  }
  return true;
}

bool Land(ScenarioSession& s, FlightRecorder& rec, std::string* why, const std::function<void(double)>& each) {
  auto pump = [&](double t) {
    rec.Pump(t);
    if (each) each(t);
  };
  if (!s.Request(delta_msg_CMD_LAND, {}, why)) return false;
  if (!s.WaitMode(delta_msg_FS_ARM_OFF, 25.0, pump)) {
    *why = "not landed (ARM_OFF) within 25 s: " + std::string(s.mode().last_transition_reason);
    return false;
  }
  return s.WaitBoardDisarmed(2.0, why, pump);
}

void Hold(ScenarioSession& s, FlightRecorder& rec, double seconds) {
  s.RunFor(seconds, [&](double t) {
    rec.Pump(t);
    return true;
  });
}

bool WaitJoints(ScenarioSession& s, const std::vector<double>& q, double timeout_s,
                const std::function<void(double)>& each) {
  bool reached = false;
  s.RunFor(timeout_s, [&](double t) {
    each(t);
    const auto now = s.joints();
    reached = now.size() == q.size();
    for (size_t j = 0; reached && j < q.size(); ++j) reached = std::abs(now[j] - q[j]) < 0.03;
    return !reached;
  });
  return reached;
}

bool WaitJoints(ScenarioSession& s, FlightRecorder& rec, const std::vector<double>& q, double timeout_s) {
  return WaitJoints(s, q, timeout_s, [&](double t) { rec.Pump(t); });
}

void CommonMetrics(ScenarioSession& s, const FlightRecorder& rec, Metrics& m) {
  const msg::BoardStatus bs = s.board_status();
  const double wall = s.wall_seconds();
  m.Set("seed", static_cast<double>(s.seed()));
  m.Set("time", s.lockstep() ? "lockstep" : "real time");
  // Real time: the twin runs at --speed 1, simulated and wall time advance together (the stack
  // starts in wall time before the mission clock). Lockstep: the mission clock is simulated time.
  const double sim = s.lockstep() ? s.Since() : wall;
  m.Set("sim_seconds", sim);
  m.Set("wall_seconds", wall);
  // The factor of the simulation itself: the start-up (launch, discovery, the simulator's 1 s
  // settle) is reported apart.
  const double mission_wall = s.mission_wall_seconds();
  m.Set("startup_wall_s", wall - mission_wall);
  m.Set("real_time_factor", s.lockstep() && mission_wall > 0 ? sim / mission_wall : 1.0);
  m.Set("allocation_mean_us", rec.allocation_mean_us());
  m.Set("allocation_p99_us", rec.allocation_p99_us());
  m.Set("allocation_fallbacks", static_cast<double>(rec.fallbacks()));
  m.Set("allocation_eased", static_cast<double>(rec.eased()));
  m.Set("ground_solves_in_flight", static_cast<double>(rec.ground_in_flight().solves));
  m.Set("allocation_ground_ms_in_flight", rec.ground_in_flight().solve_ms);
  m.Set("chain_latency_samples", static_cast<double>(bs.chain_latency_count));
  m.Set("chain_latency_p50_us", bs.chain_latency_count ? bs.chain_latency_p50_us : NAN);
  m.Set("chain_latency_p99_us", bs.chain_latency_count ? bs.chain_latency_p99_us : NAN);
  m.Set("chain_hops_p50_us", rec.chain_hops_us(0.5));  // state, flight command, board command
  m.Set("chain_hops_p99_us", rec.chain_hops_us(0.99));
  // The edges of the flight envelope (envelope_monitor.hpp).
  const EnvelopeStats& e = rec.envelope();
  m.Set("takeoffs", static_cast<double>(e.takeoffs));
  m.Set("landings", static_cast<double>(e.landings));
  m.Set("takeoff_overshoot_m", e.takeoff_overshoot_m);
  m.Set("takeoff_time_s", e.takeoff_time_s);
  m.Set("landing_time_s", e.landing_time_s);
  m.Set("touchdown_to_disarm_s", e.touchdown_to_disarm_s);
  m.Set("max_downward_thrust_N", e.max_downward_thrust_N);
  m.Set("max_vectoring_step_rad", e.max_vectoring_step_rad);
  // On the ground: the friction pyramid and the other limits on every command sent.
  if (const auto& g = rec.ground_constraints(); g.samples > 0) {
    m.Set("ground_commands", static_cast<double>(g.samples));
    m.Set("max_friction_ratio", g.max_friction_ratio);
    m.Set("friction_mu", g.friction_mu);
    m.Set("max_constraint_violation", g.max_violation);
  }
}

void FlightMetrics(const std::string& scenario, bool landed, const TrackingStats& t, Metrics& m) {
  m.Set("scenario", scenario);
  m.Set("landed", landed);
  m.Set("mean_power_W", t.mean_power_W);
  m.Set("pos_rms_m", t.pos_rms);
  m.Set("pos_max_m", t.pos_max);
  m.Set("att_rms_rad", t.att_rms);
  m.Set("att_max_rad", t.att_max);
}

bool PlotScenario(const std::string& out, const std::string& name) {
  const std::string cmd =
      "/usr/bin/python3 " + SourceDir() + "/tools/analysis/plot_scenario.py " + out + " " + name + " > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace delta::tools
