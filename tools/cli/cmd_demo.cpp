// delta demo: the main job. Until the flight stack exists it runs the richest end-to-end thing
// the project has: bringup/demo.yaml (two component processes exchanging data over DDS through
// the launcher) observed from this process, and writes results/demo/report.md, metrics.json,
// samples.csv and plots.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli_args.hpp"
#include "commands.hpp"
#include "child.hpp"
#include <Eigen/Geometry>

#include "delta/runtime/error.hpp"
#include "delta/runtime/liveness_monitor.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/stats.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::tools {

namespace fs = std::filesystem;

std::string SourceDir() {
  const char* env = std::getenv("DELTA_SOURCE_DIR");
  return env ? env : DELTA_SOURCE_DIR_DEFAULT;
}

int CmdDemo(int argc, char** argv) {
  double m_sil_z_max = 0;
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--out", "--seconds"});
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "info"));
  auto log = runtime::MakeLogger("demo");
  const std::string out = a.Get("--out", "results/demo");
  const double seconds = a.GetDouble("--seconds", 10.0);
  fs::create_directories(out);
  const auto dds = DdsFromArgs(a, 17);
  const std::string bringup = SourceDir() + "/bringup/demo.yaml";
  log->info("NOTE: ground control and the circle/transformation missions are not implemented yet; this demo runs the runtime "
            "exchange ({}), a hover mission of the flight stack in the SIL twin, and the design analyses", bringup);

  runtime::Participant p(dds, {"delta-demo", ""});
  runtime::Reader<msg::MocapPose> pose(p, msg::topic::kDemoPose, msg::QosClass::kStream, {std::nullopt, 64});
  runtime::Reader<msg::MocapPose> echo(p, msg::topic::kDemoEcho, msg::QosClass::kStream, {std::nullopt, 64});
  runtime::LivenessMonitor monitor(p);

  const pid_t launcher = SpawnProcess({BinDir() + "/delta", "launch", bringup, "--all-local", "--duration",
                                       std::to_string(seconds + 2.0), "--domain", std::to_string(dds.domain_id)},
                                      {}, -1);
  std::ofstream csv(out + "/samples.csv");
  csv << "t_s,topic,x_m,y_m,latency_us\n";
  runtime::SampleWindow latency_us(1 << 20);
  std::vector<runtime::Received<msg::MocapPose>> buf;
  size_t n_pose = 0, n_echo = 0;
  std::optional<int64_t> t0;
  int64_t first_ns[2] = {0, 0}, last_ns[2] = {0, 0};
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (elapsed() < seconds + 1.0) {
    monitor.Poll();
    for (auto* r : {&pose, &echo}) {
      buf.clear();
      r->Take(buf, 64);
      for (const auto& s : buf) {
        const auto& m = s.value;
        if (!t0) t0 = m.header.sample_stamp_ns;
        const bool is_echo = r == &echo;
        const double lat = static_cast<double>(m.header.stamp_ns - m.header.sample_stamp_ns) * 1e-3;
        const int k = is_echo ? 1 : 0;
        if (first_ns[k] == 0) first_ns[k] = m.header.stamp_ns;
        last_ns[k] = m.header.stamp_ns;
        if (is_echo) {
          ++n_echo;
          latency_us.Add(lat);
        } else {
          ++n_pose;
        }
        csv << static_cast<double>(m.header.sample_stamp_ns - *t0) * 1e-9 << "," << (is_echo ? "echo" : "pose") << ","
            << m.p_WB_m[0] << "," << m.p_WB_m[1] << "," << (is_echo ? lat : 0.0) << "\n";
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int st = 0;
  waitpid(launcher, &st, 0);
  const int launch_rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  csv.close();
  const double secs = static_cast<double>(last_ns[0] - first_ns[0]) * 1e-9;
  auto rate = [&](int k, size_t n) { return n > 1 ? static_cast<double>(n - 1) / (static_cast<double>(last_ns[k] - first_ns[k]) * 1e-9) : 0.0; };
  const double pose_hz = rate(0, n_pose);
  const double echo_hz = rate(1, n_echo);
  const double delivered = n_pose ? static_cast<double>(n_echo) / static_cast<double>(n_pose) : 0.0;
  std::ofstream m(out + "/metrics.json");
  m << "{\n  \"kind\": \"runtime_demo\",\n  \"note\": \"flight stack not implemented yet; two-process DDS exchange\",\n"
    << "  \"seconds\": " << secs << ",\n  \"pose_rate_hz\": " << pose_hz << ",\n  \"echo_rate_hz\": " << echo_hz
    << ",\n  \"echo_delivery_ratio\": " << delivered << ",\n  \"hop_latency_median_us\": " << latency_us.Quantile(0.5)
    << ",\n  \"hop_latency_p99_us\": " << latency_us.Quantile(0.99) << ",\n  \"hop_latency_max_us\": " << latency_us.max()
    << ",\n  \"components_seen\": " << monitor.components().size() << ",\n  \"launcher_exit_code\": " << launch_rc << "\n}\n";
  m.close();
  const std::string plot = "/usr/bin/python3 " + SourceDir() + "/tools/analysis/plot_demo.py " + out;
  const bool plotted = std::system(plot.c_str()) == 0;
  std::ofstream r(out + "/report.md");
  r << "# DELTA demo report\n\n"
    << "**Scope.** Implemented so far: the runtime, the model and allocation, the SIL twin with the Spinal bridge, and a first "
    << "flight stack (estimator, flight allocator, supervisor) flying a hover mission below. The circle and aerial-transformation "
    << "missions, ground control (standing, rolling) and energy figures are not implemented yet. First, the runtime end to end: "
    << "`" << bringup << "` launched by `delta launch --all-local` as two processes (`source`: a pose source at 100 Hz; "
    << "`echo`: a trigger-activated executor republishing every pose), observed over DDS from a third process "
    << "with the loopback-only configuration (domain " << dds.domain_id << ").\n\n"
    << "| metric | value |\n|---|---|\n"
    << "| pose rate | " << pose_hz << " Hz |\n| echo rate | " << echo_hz << " Hz |\n"
    << "| echoed / sent | " << delivered << " |\n"
    << "| source tick -> echo publication, median | " << latency_us.Quantile(0.5) << " us |\n"
    << "| same, p99 | " << latency_us.Quantile(0.99) << " us |\n"
    << "| components seen by heartbeat | " << monitor.components().size() << " |\n"
    << "| launcher exit code | " << launch_rc << " |\n\n";
  if (plotted) r << "![path](path.png)\n\n![latency](latency.png)\n";
  else r << "(plots not generated: python3-matplotlib missing)\n";
  // The flight stack in the SIL twin (bringup/sil_flight.yaml: delta_sim, spinal_bridge, estimator,
  // flight_allocator, mode_supervisor as five processes), driven through the supervisor as a user
  // would: arm, take off to 0.8 m, hover 10 s, land.
  r << "\n## Hover mission: the flight stack in the SIL twin\n\n";
  {
    runtime::Writer<msg::ModeCommand> cmd(p, msg::topic::kModeCommand, msg::QosClass::kRequest);
    runtime::Reader<msg::ModeState> mode(p, msg::topic::kModeState, msg::QosClass::kLatched);
    runtime::Reader<msg::RobotState> state(p, msg::topic::kRobotState, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::ActuatorCommand> board(p, msg::topic::kBoardCommand, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::BoardStatus> status(p, msg::topic::kBoardStatus, msg::QosClass::kLatched);
    const pid_t sil = SpawnProcess({BinDir() + "/delta", "launch", SourceDir() + "/bringup/sil_flight.yaml", "--all-local", "--duration", "70",
                                    "--domain", std::to_string(dds.domain_id)},
                                   {}, -1);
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
    r << "`bringup/sil_flight.yaml`: five processes over DDS, the board behind a pty. Mission: arm, take off to 0.8 m, hover "
      << "10 s, land, all through `delta/mode/command` as `delta cmd` does.\n\n| metric | value |\n|---|---|\n"
      << "| armed / hovering / landed | " << armed << " / " << hovering << " / " << landed << " |\n"
      << "| takeoff to HOVER | " << takeoff_s << " s |\n"
      << "| hover position RMS x, y, z | " << pos_rms.x() << ", " << pos_rms.y() << ", " << pos_rms.z() << " m |\n"
      << "| hover attitude RMS roll, pitch, yaw (CoG frame) | " << att_rms.x() << ", " << att_rms.y() << ", " << att_rms.z() << " rad |\n"
      << "| max commanded thrust | " << max_thrust << " N (limit 26.5 N) |\n| IMU on DDS | " << imu_hz << " Hz |\n"
      << "| serial rx / tx | " << bs.rx_Bps * 1e-3 << " / " << bs.tx_Bps * 1e-3 << " kB/s |\n\n"
      << "Paper's circle experiment (for scale, not the same mission): position RMS 0.0466, 0.0478, 0.0209 m.\n\n"
      << (plotted ? "![hover](hover.png)\n\n" : "");
    if (plotted) std::system(("/usr/bin/python3 " + SourceDir() + "/tools/analysis/plot_demo.py " + out + " hover").c_str());
    std::ofstream hm(out + "/hover_metrics.json");
    hm << "{\n  \"scenario\": \"hover\",\n  \"landed\": " << (landed ? "true" : "false") << ",\n  \"pos_rms_m\": [" << pos_rms.x() << ", "
       << pos_rms.y() << ", " << pos_rms.z() << "],\n  \"att_rms_rad\": [" << att_rms.x() << ", " << att_rms.y() << ", " << att_rms.z()
       << "],\n  \"max_thrust_N\": " << max_thrust << "\n}\n";
    m_sil_z_max = landed ? 1.0 : 0.0;
    log->info("hover mission: armed {} hovering {} landed {}, position RMS [{:.3f} {:.3f} {:.3f}] m", armed, hovering, landed, pos_rms.x(),
              pos_rms.y(), pos_rms.z());
  }

  // The model and allocation analyses, so that the report shows the mathematical core too.
  r << "\n## Model and allocation analyses\n\nEach runs as `delta analyze <name>`; full metrics in the sub-folders.\n\n";
  for (const std::string name : {"tilt", "joint-torque", "payload", "ee-force", "alloc-bench"}) {
    const std::string dir = out + "/analyze/" + name;
    const std::string cmd = BinDir() + "/delta analyze " + name + " --out " + dir + (name == "alloc-bench" ? " --trials 300" : "") +
                            " > " + dir + ".log 2>&1";
    fs::create_directories(dir);
    const int arc = std::system(cmd.c_str());
    std::ifstream logf(dir + ".log");
    r << "### " << name << (arc == 0 ? "" : " (FAILED)") << "\n\n```\n" << logf.rdbuf() << "```\n\n";
  }
  log->info("wrote {}/report.md: pose {:.1f} Hz, echo {:.1f} Hz, hop median {:.0f} us p99 {:.0f} us", out, pose_hz, echo_hz,
            latency_us.Quantile(0.5), latency_us.Quantile(0.99));
  const bool ok = launch_rc == 0 && n_echo > 0 && delivered > 0.9 && m_sil_z_max > 0.5;
  if (!ok) log->error("demo failed: launcher exit {}, {} echoes for {} poses, hover mission landed: {}", launch_rc, n_echo, n_pose, m_sil_z_max > 0.5);
  return ok ? 0 : 1;
}

}  // namespace delta::tools
