// The hover scenario: the flight stack in the SIL twin from bringup/sil_flight.yaml, driven through
// the supervisor as a user would (arm, take off to 0.8 m, hover 10 s, land); writes
// DIR/metrics.json, DIR/hover.csv and DIR/hover.png.
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>
#include <thread>

#include <Eigen/Geometry>

#include "child.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "private_bringup.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::tools {

namespace {

// The launch arguments that put the stack on the scenario's own DDS domain and partition.
std::vector<std::string> LaunchArgs(const std::string& bringup, const char* duration_s, const runtime::DdsConfig& dds) {
  std::vector<std::string> a = {BinDir() + "/delta", "launch", bringup, "--all-local", "--duration", duration_s,
                                "--domain", std::to_string(dds.domain_id)};
  if (!dds.partition.empty()) a.insert(a.end(), {"--partition", dds.partition});
  return a;
}

// A private copy of bringup/sil_flight.yaml with its own pty link, so that scenarios (and tests)
// can run side by side.
PrivateBringup ScenarioBringup() {
  const std::string tag = "scenario_" + std::to_string(getpid());
  return PrivateBringup(SourceDir() + "/bringup/sil_flight.yaml", "/tmp/delta_spinal_flight", "/tmp/delta_spinal_" + tag, tag);
}

}  // namespace

HoverResult RunHoverScenario(const runtime::DdsConfig& dds, const std::string& out, unsigned seed) {
  HoverResult h;
  std::filesystem::create_directories(out);
  runtime::Participant p(dds, {"delta-scenario", ""});
  const auto wall0 = std::chrono::steady_clock::now();
  {
    runtime::Writer<msg::ModeCommand> cmd(p, msg::topic::kModeCommand, msg::QosClass::kRequest);
    runtime::Reader<msg::ModeState> mode(p, msg::topic::kModeState, msg::QosClass::kLatched);
    runtime::Reader<msg::RobotState> state(p, msg::topic::kRobotState, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::ActuatorCommand> board(p, msg::topic::kBoardCommand, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::BoardStatus> status(p, msg::topic::kBoardStatus, msg::QosClass::kLatched);
    const PrivateBringup bringup = ScenarioBringup();
    const pid_t sil = SpawnProcess(LaunchArgs(bringup.path(), "70", dds),
                                   {"DELTA_SIM_SEED=" + std::to_string(seed)}, -1);
    const auto t0 = std::chrono::steady_clock::now();
    auto since = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    msg::RobotState st{};
    msg::ModeState ms{};
    auto wait_mode = [&](delta_msg_FlightState want, double timeout) {
      const double until = since() + timeout;
      while (since() < until) {
        if (mode.TakeLatest(ms) && ms.flight_state == want) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      return false;
    };
    uint32_t id = 0;
    auto request = [&](delta_msg_ModeCommandKind k) {
      msg::ModeCommand c{};
      c.request_id = ++id;
      c.kind = k;
      std::snprintf(c.source, sizeof c.source, "demo");
      cmd.Write(c);
    };
    while (since() < 25 && !(state.TakeLatest(st) && st.valid && cmd.matched() > 0)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the twin settles on the ground
    state.TakeLatest(st);
    const Eigen::Vector3d start(st.p_WC_m[0], st.p_WC_m[1], st.p_WC_m[2]);
    request(delta_msg_CMD_ARM);
    const bool armed = wait_mode(delta_msg_FS_ARM_ON, 5);
    request(delta_msg_CMD_TAKEOFF);
    const double t_takeoff = since();
    const bool hovering = armed && wait_mode(delta_msg_FS_HOVER, 25);
    const double takeoff_s = since() - t_takeoff;
    std::ofstream csv(out + "/hover.csv");
    csv << "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n";
    Eigen::Vector3d sq_p = Eigen::Vector3d::Zero(), sq_a = Eigen::Vector3d::Zero();
    int n = 0;
    double max_thrust = 0;
    size_t n_imu = 0;
    const Eigen::Vector3d target = start + Eigen::Vector3d(0, 0, 0.8);
    std::vector<runtime::Received<msg::RobotState>> states;
    std::vector<runtime::Received<msg::ActuatorCommand>> cmds;
    std::vector<runtime::Received<msg::ImuSample>> imus;
    const double t_hover = since();
    while (hovering && since() < t_hover + 10.0) {
      states.clear();
      state.Take(states, 64);
      for (const auto& rs : states) {
        const auto& s2 = rs.value;
        const Eigen::Vector3d pe = Eigen::Vector3d(s2.p_WC_m[0], s2.p_WC_m[1], s2.p_WC_m[2]) - target;
        const Eigen::Matrix3d R = Eigen::Quaterniond(s2.q_WC[0], s2.q_WC[1], s2.q_WC[2], s2.q_WC[3]).toRotationMatrix();
        const Eigen::Vector3d rpy(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0)));
        sq_p += pe.cwiseAbs2();
        sq_a += rpy.cwiseAbs2();
        ++n;
        csv << since() - t_hover << "," << pe.x() << "," << pe.y() << "," << pe.z() << "," << rpy.x() << "," << rpy.y() << "," << rpy.z() << "\n";
      }
      cmds.clear();
      board.Take(cmds, 64);
      for (const auto& c : cmds) {
        for (int i = 0; i < c.value.rotor_count; ++i) max_thrust = std::max(max_thrust, c.value.thrust_N[i]);
      }
      imus.clear();
      n_imu += imu.Take(imus, 64);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    csv.close();
    const double imu_hz = static_cast<double>(n_imu) / std::max(1e-3, since() - t_hover);
    msg::BoardStatus bs{};
    status.TakeLatest(bs);
    request(delta_msg_CMD_LAND);
    const bool landed = hovering && wait_mode(delta_msg_FS_ARM_OFF, 25);
    kill(sil, SIGTERM);
    int sst = 0;
    waitpid(sil, &sst, 0);
    const Eigen::Vector3d pos_rms = n ? Eigen::Vector3d((sq_p / n).cwiseSqrt()) : Eigen::Vector3d::Constant(NAN);
    const Eigen::Vector3d att_rms = n ? Eigen::Vector3d((sq_a / n).cwiseSqrt()) : Eigen::Vector3d::Constant(NAN);
    h.armed = armed;
    h.hovering = hovering;
    h.landed = landed;
    h.takeoff_s = takeoff_s;
    h.pos_rms = pos_rms;
    h.att_rms = att_rms;
    h.max_thrust_N = max_thrust;
    h.imu_hz = imu_hz;
    h.rx_kBps = bs.rx_Bps * 1e-3;
    h.tx_kBps = bs.tx_Bps * 1e-3;
    h.hover_seconds = 10.0;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  // Real-time pacing: simulated and wall time advance together in this scenario.
  std::ofstream m(out + "/metrics.json");
  m << "{\n  \"scenario\": \"hover\",\n  \"seed\": " << seed << ",\n  \"landed\": " << (h.landed ? "true" : "false")
    << ",\n  \"pos_rms_m\": [" << h.pos_rms.x() << ", " << h.pos_rms.y() << ", " << h.pos_rms.z() << "],\n  \"att_rms_rad\": ["
    << h.att_rms.x() << ", " << h.att_rms.y() << ", " << h.att_rms.z() << "],\n  \"max_thrust_N\": " << h.max_thrust_N
    << ",\n  \"takeoff_s\": " << h.takeoff_s << ",\n  \"sim_seconds\": " << wall << ",\n  \"wall_seconds\": " << wall
    << ",\n  \"real_time_factor\": 1.0\n}\n";
  std::system(("/usr/bin/python3 " + SourceDir() + "/tools/analysis/plot_demo.py " + out + " hover > /dev/null 2>&1").c_str());
  return h;
}

// Mocap stops (at 12 s of simulated time, while hovering): the estimator turns unhealthy, the
// supervisor force-lands and stops the command stream, the bridge sends FORCE_LANDING before the
// board's own 500 ms failsafe. Metrics: reaction_s (last mocap sample -> FORCE_LANDING), landed.
int RunMocapLossScenario(const runtime::DdsConfig& dds, const std::string& out, unsigned seed) {
  std::filesystem::create_directories(out);
  runtime::Participant p(dds, {"delta-scenario", ""});
  runtime::Writer<msg::ModeCommand> cmd(p, msg::topic::kModeCommand, msg::QosClass::kRequest);
  runtime::Reader<msg::ModeState> mode(p, msg::topic::kModeState, msg::QosClass::kLatched);
  runtime::Reader<msg::RobotState> state(p, msg::topic::kRobotState, msg::QosClass::kStream);
  runtime::Reader<msg::MocapPose> mocap(p, msg::topic::kMocapPose, msg::QosClass::kStream, {std::nullopt, 64});
  runtime::Reader<msg::BoardStatus> status(p, msg::topic::kBoardStatus, msg::QosClass::kLatched);
  const PrivateBringup bringup = ScenarioBringup();
  const pid_t sil = SpawnProcess(LaunchArgs(bringup.path(), "45", dds),
                                 {"DELTA_SIM_SEED=" + std::to_string(seed), "DELTA_SIM_MOCAP_DROPOUT_S=12"}, -1);
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  msg::RobotState st{};
  msg::ModeState ms{};
  while (since() < 25 && !(state.TakeLatest(st) && st.valid && cmd.matched() > 0)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  uint32_t id = 0;
  auto request = [&](delta_msg_ModeCommandKind k) {
    msg::ModeCommand c{};
    c.request_id = ++id;
    c.kind = k;
    cmd.Write(c);
  };
  request(delta_msg_CMD_ARM);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  request(delta_msg_CMD_TAKEOFF);
  double last_mocap = -1, t_force = -1, t_board_landing = -1;
  bool hovered = false, stopped = false;
  std::vector<runtime::Received<msg::MocapPose>> poses;
  msg::BoardStatus bs{};
  while (since() < 40) {
    poses.clear();
    if (mocap.Take(poses, 64) > 0) last_mocap = since();
    if (mode.TakeLatest(ms)) {
      hovered = hovered || ms.flight_state == delta_msg_FS_HOVER;
      if (ms.flight_state == delta_msg_FS_FORCE_LANDING && t_force < 0) t_force = since();
      if (t_force > 0 && ms.flight_state == delta_msg_FS_ARM_OFF) {
        stopped = true;
        break;
      }
    }
    if (status.TakeLatest(bs) && bs.force_landing && t_board_landing < 0) t_board_landing = since();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::string reason = ms.last_transition_reason;
  // Landed means the board acknowledged ARM_OFF: with mocap gone the estimator's velocity is not
  // evidence of anything.
  bool board_disarmed = false;
  for (const auto until = since() + 3.0; stopped && !board_disarmed && since() < until;) {
    if (status.TakeLatest(bs)) board_disarmed = bs.ack_valid && !bs.armed;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(sil, SIGTERM);
  int sst = 0;
  waitpid(sil, &sst, 0);
  const double reaction = t_force > 0 && last_mocap > 0 ? t_force - last_mocap : NAN;
  const double board = t_board_landing > 0 && last_mocap > 0 ? t_board_landing - last_mocap : NAN;
  const bool landed = stopped && board_disarmed;
  std::ofstream m(out + "/metrics.json");
  m << "{\n  \"scenario\": \"failsafe_mocap_loss\",\n  \"seed\": " << seed << ",\n  \"hovered_before_loss\": " << (hovered ? "true" : "false")
    << ",\n  \"reaction_s\": " << reaction << ",\n  \"board_force_landing_after_s\": " << board << ",\n  \"landed\": "
    << (landed ? "true" : "false") << ",\n  \"reason\": \"" << reason << "\"\n}\n";
  std::printf("failsafe_mocap_loss: hovered %s, reaction %.3f s (supervisor FORCE_LANDING), board force landing %.3f s after the last mocap "
              "sample, landed %s (%s)\nwrote %s/metrics.json\n",
              hovered ? "true" : "false", reaction, board, landed ? "true" : "false", reason.c_str(), out.c_str());
  return hovered && landed && reaction < 1.0 ? 0 : 1;
}

int CmdScenario(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--seed", "--out"});
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "info"));
  const auto& pos = a.positional();
  if (pos.size() != 2 || pos[0] != "run") throw runtime::ConfigError("usage: delta scenario run hover [--seed N] [--out DIR]");
  const std::string out = a.Get("--out", "results/" + pos[1]);
  const unsigned seed = static_cast<unsigned>(a.GetDouble("--seed", 1));
  if (pos[1] == "failsafe_mocap_loss") return RunMocapLossScenario(DdsFromArgs(a, 23), out, seed);
  if (pos[1] != "hover") {
    throw runtime::ConfigError("unknown scenario '" + pos[1] + "' (available: hover, failsafe_mocap_loss; circle, aerial_transform and the ground scenarios are not implemented yet)");
  }
  const HoverResult h = RunHoverScenario(DdsFromArgs(a, 23), out, seed);
  std::printf("hover: landed %s, pos_rms_m [%.4f, %.4f, %.4f], att_rms_rad [%.4f, %.4f, %.4f], max_thrust_N %.2f\nwrote %s/metrics.json\n",
              h.landed ? "true" : "false", h.pos_rms.x(), h.pos_rms.y(), h.pos_rms.z(), h.att_rms.x(), h.att_rms.y(), h.att_rms.z(), h.max_thrust_N,
              out.c_str());
  return h.landed ? 0 : 1;
}

}  // namespace delta::tools
