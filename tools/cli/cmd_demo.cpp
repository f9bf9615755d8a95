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
#include "delta/allocation/flight_allocation.hpp"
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
  log->info("NOTE: the flight stack does not exist yet; this demo runs {} (two processes over DDS) for {:.0f} s", bringup, seconds);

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
    << "**Scope.** The flight and ground stacks are not implemented yet. This run shows the foundation end to end: "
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
  // The SIL twin: delta_sim (MuJoCo + emulated Spinal board on a pty) and the Spinal bridge from
  // bringup/sil.yaml; an open-loop hop (no flight controller exists yet) commanded over DDS.
  r << "\n## SIL twin: open-loop hop through the real serial protocol\n\n";
  {
    const auto desc = model::LoadRobotDescription(SourceDir() + "/config/robot_delta.yaml");
    model::Kinematics k(desc);
    ComputeKinematics(desc, k, desc.standard_joint_angles_rad, Eigen::VectorXd::Zero(desc.link_count()));
    alloc::Wrench w;
    w << 0, 0, 1.25 * k.mass_kg * desc.gravity_mps2, 0, 0, 0;
    alloc::FlightAllocator allocator(desc.link_count());
    const auto lift = allocator.Solve(alloc::MakeRotorGeometry(desc, k), w);
    runtime::Writer<msg::ActuatorCommand> cmd(p, msg::topic::kBoardCommand, msg::QosClass::kCommand);
    runtime::Reader<msg::MocapPose> mocap(p, msg::topic::kMocapPose, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::ImuSample> imu(p, msg::topic::kImu, msg::QosClass::kStream, {std::nullopt, 64});
    runtime::Reader<msg::BoardStatus> status(p, msg::topic::kBoardStatus, msg::QosClass::kLatched);
    const pid_t sil = SpawnProcess({BinDir() + "/delta", "launch", SourceDir() + "/bringup/sil.yaml", "--all-local", "--duration", "14",
                                    "--domain", std::to_string(dds.domain_id)},
                                   {}, -1);
    std::ofstream sil_csv(out + "/sil.csv");
    sil_csv << "t_s,z_m,armed\n";
    msg::BoardStatus st{};
    const auto t0 = std::chrono::steady_clock::now();
    auto since = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    while (since() < 8.0 && !(status.TakeLatest(st) && st.link_up)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    size_t n_imu = 0;
    double z_max = -1, z_rest = -1, t_link = since();
    std::vector<runtime::Received<msg::MocapPose>> poses;
    std::vector<runtime::Received<msg::ImuSample>> imus;
    msg::ActuatorCommand c{};
    c.rotor_count = static_cast<uint8_t>(desc.link_count());
    for (int i = 0; i < desc.link_count(); ++i) {
      c.thrust_N[i] = lift.lambda[i];
      c.vectoring_rad[i] = lift.phi[i];
    }
    const double t_cmd = since() + 1.0;
    while (since() < t_cmd + 4.0) {
      const double t = since();
      c.armed = t >= t_cmd && t < t_cmd + 0.8;  // 0.8 s of lift, then disarmed
      if (t >= t_cmd && t < t_cmd + 1.5) cmd.Write(c);
      poses.clear();
      mocap.Take(poses, 64);
      for (const auto& m : poses) {
        const double z = m.value.p_WB_m[2];
        if (t < t_cmd) z_rest = z;
        z_max = std::max(z_max, z);
        sil_csv << static_cast<double>(m.value.header.sample_stamp_ns) * 1e-9 << "," << z << "," << (c.armed ? 1 : 0) << "\n";
      }
      imus.clear();
      n_imu += imu.Take(imus, 64);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    status.TakeLatest(st);
    kill(sil, SIGTERM);
    int sst = 0;
    waitpid(sil, &sst, 0);
    sil_csv.close();
    const double imu_hz = static_cast<double>(n_imu) / (since() - t_link);
    r << "`bringup/sil.yaml` (delta_sim + spinal_bridge), link up after " << t_link << " s. Open loop, no controller: the "
      << "allocation of 1.25 m g straight up for 0.8 s, then disarmed.\n\n| metric | value |\n|---|---|\n"
      << "| rest height (mocap) | " << z_rest << " m |\n| highest point | " << z_max << " m |\n"
      << "| IMU on DDS | " << imu_hz << " Hz |\n| serial rx / tx | " << st.rx_Bps * 1e-3 << " / " << st.tx_Bps * 1e-3 << " kB/s |\n"
      << "| serial frames / checksum errors | " << st.frames << " / " << st.checksum_errors << " |\n\n"
      << (plotted ? "![SIL hop](sil_hop.png)\n\n" : "");
    if (plotted) std::system(("/usr/bin/python3 " + SourceDir() + "/tools/analysis/plot_demo.py " + out + " sil").c_str());
    m_sil_z_max = z_max;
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
  const bool ok = launch_rc == 0 && n_echo > 0 && delivered > 0.9 && m_sil_z_max > 0.2;
  if (!ok) log->error("demo failed: launcher exit {}, {} echoes for {} poses, SIL hop to {:.2f} m", launch_rc, n_echo, n_pose, m_sil_z_max);
  return ok ? 0 : 1;
}

}  // namespace delta::tools
