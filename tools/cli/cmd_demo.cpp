// delta demo: the main job. The runtime exchange (bringup/demo.yaml, two processes over DDS), the
// paper's flight experiments and a failsafe (demo_flight_section.cpp), the ground experiments and the
// air/ground energy comparison (demo_ground_section.cpp) in the SIL twin, and the
// design analyses; writes results/demo/report.md with metrics next to the paper's and plots.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "child.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/liveness_monitor.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/stats.hpp"
#include "delta/runtime/topic.hpp"
#include "scenario/demo_aerial_section.hpp"
#include "scenario/demo_flight_section.hpp"
#include "scenario/demo_ground_section.hpp"

namespace delta::tools {

namespace fs = std::filesystem;

namespace {

// The runtime end to end: bringup/demo.yaml's two processes, observed over DDS from this one.
struct RuntimeExchange {
  size_t n_pose = 0, n_echo = 0;
  double seconds = 0, pose_hz = 0, echo_hz = 0, delivered = 0;
  runtime::SampleWindow latency_us{1 << 20};
  size_t components_seen = 0;
  int launch_rc = -1;
};

RuntimeExchange ObserveRuntimeExchange(const runtime::DdsConfig& dds, const std::string& bringup,
                                       const std::string& out, double seconds) {
  runtime::Participant p(dds, {"delta-demo", ""});
  runtime::Reader<msg::MocapPose> pose(p, msg::topic::kDemoPose, msg::QosClass::kStream, {64});
  runtime::Reader<msg::MocapPose> echo(p, msg::topic::kDemoEcho, msg::QosClass::kStream, {64});
  runtime::LivenessMonitor monitor(p);
  const pid_t launcher = SpawnProcess({BinDir() + "/delta", "launch", bringup, "--all-local", "--duration",
                                       std::to_string(seconds + 2.0), "--domain", std::to_string(dds.domain_id)},
                                      {}, -1);
  std::ofstream csv(out + "/samples.csv");
  csv << "t_s,topic,x_m,y_m,latency_us\n";
  RuntimeExchange ex;
  std::vector<runtime::Received<msg::MocapPose>> buf;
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
          ++ex.n_echo;
          ex.latency_us.Add(lat);
        } else {
          ++ex.n_pose;
        }
        csv << static_cast<double>(m.header.sample_stamp_ns - *t0) * 1e-9 << "," << (is_echo ? "echo" : "pose") << ","
            << m.p_WB_m[0] << "," << m.p_WB_m[1] << "," << (is_echo ? lat : 0.0) << "\n";
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int st = 0;
  waitpid(launcher, &st, 0);
  ex.launch_rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  ex.seconds = static_cast<double>(last_ns[0] - first_ns[0]) * 1e-9;
  auto rate = [&](int k, size_t n) {
    return n > 1 ? static_cast<double>(n - 1) / (static_cast<double>(last_ns[k] - first_ns[k]) * 1e-9) : 0.0;
  };
  ex.pose_hz = rate(0, ex.n_pose);
  ex.echo_hz = rate(1, ex.n_echo);
  ex.delivered = ex.n_pose ? static_cast<double>(ex.n_echo) / static_cast<double>(ex.n_pose) : 0.0;
  ex.components_seen = monitor.components().size();
  return ex;
}

void WriteExchangeMetrics(const std::string& out, const RuntimeExchange& ex) {
  const nlohmann::json m = {{"kind", "runtime_demo"},
                            {"note", "two-process DDS exchange; flight scenarios in their own folders"},
                            {"seconds", ex.seconds},
                            {"pose_rate_hz", ex.pose_hz},
                            {"echo_rate_hz", ex.echo_hz},
                            {"echo_delivery_ratio", ex.delivered},
                            {"hop_latency_median_us", ex.latency_us.Quantile(0.5)},
                            {"hop_latency_p99_us", ex.latency_us.Quantile(0.99)},
                            {"hop_latency_max_us", ex.latency_us.max()},
                            {"components_seen", ex.components_seen},
                            {"launcher_exit_code", ex.launch_rc}};
  std::ofstream(out + "/metrics.json") << m.dump(2) << "\n";
}

void WriteExchangeSection(std::ostream& r, const RuntimeExchange& ex, const std::string& bringup, int domain,
                          bool plotted) {
  r << "# DELTA demo report\n\n"
    << "**Scope.** Implemented so far: the runtime, the model and allocation, the SIL twin with the Spinal bridge, the "
       "flight "
    << "stack (estimator, flight allocator, supervisor) flying the paper's hover, circle and aerial-transformation "
       "experiments, "
    << "and the ground stack (ground allocator, ground modes of the supervisor) standing up, withstanding pushes, "
       "rolling "
    << "straight and on a circle, and going from the air to the ground and back, with the air/ground energy "
       "comparison; "
    << "manipulation (whole-body IK, joystick) comes later. First, the runtime end to end: "
    << "`" << bringup
    << "` launched by `delta launch --all-local` as two processes (`source`: a pose source at 100 Hz; "
    << "`echo`: a trigger-activated executor republishing every pose), observed over DDS from a third process "
    << "with the loopback-only configuration (domain " << domain << ").\n\n"
    << "| metric | value |\n|---|---|\n"
    << "| pose rate | " << ex.pose_hz << " Hz |\n| echo rate | " << ex.echo_hz << " Hz |\n"
    << "| echoed / sent | " << ex.delivered << " |\n"
    << "| source tick -> echo publication, median | " << ex.latency_us.Quantile(0.5) << " us |\n"
    << "| same, p99 | " << ex.latency_us.Quantile(0.99) << " us |\n"
    << "| components seen by heartbeat | " << ex.components_seen << " |\n"
    << "| launcher exit code | " << ex.launch_rc << " |\n\n";
  if (plotted)
    r << "![path](path.png)\n\n![latency](latency.png)\n";
  else
    r << "(plots not generated: python3-matplotlib missing)\n";
}

// Seed campaigns: the same missions on robots and starts the controller was not tuned on.
bool WriteCampaignSection(std::ostream& r, const runtime::DdsConfig& dds, const std::string& out) {
  r << "\n## Seed campaigns\n\nEach seed draws the start pose, mass, CoG and motor spread of the twin (README, Seeds "
       "and campaigns); "
    << "`delta scenario campaign NAME --seeds A-B --container`. Per-seed outputs in `campaign/NAME/seed-N/`.\n\n";
  bool ok = true;
  for (const auto& [name, seeds] : std::vector<std::pair<std::string, std::string>>{
           {"hover", "2-7"}, {"air_ground", "2-4"}, {"transport", "2-4"}}) {
    const std::string dir = out + "/campaign/" + name;
    const std::string cmd = BinDir() + "/delta scenario campaign " + name + " --seeds " + seeds +
                            " --container --jobs 2 --out " + dir + " --domain " + std::to_string(dds.domain_id) +
                            (dds.partition.empty() ? "" : " --partition " + dds.partition) + " > " + dir + ".log 2>&1";
    fs::create_directories(dir);
    ok = std::system(cmd.c_str()) == 0 && ok;
    std::ifstream summary(dir + "/summary.md");
    std::string line;
    // The summary's own title becomes a sub-heading of this section.
    while (std::getline(summary, line))
      r << (line.rfind("# ", 0) == 0 ? "##" + line : line.rfind("## ", 0) == 0 ? "#" + line : line) << "\n";
    r << "\n";
  }
  return ok;
}

// The model and allocation analyses, so that the report shows the mathematical core too.
void WriteAnalysesSection(std::ostream& r, const std::string& out) {
  r << "\n## Model and allocation analyses\n\nEach runs as `delta analyze <name>`; full metrics in the "
       "sub-folders.\n\n";
  for (const std::string name : {"tilt", "joint-torque", "payload", "ee-force", "alloc-bench"}) {
    const std::string dir = out + "/analyze/" + name;
    const std::string cmd = BinDir() + "/delta analyze " + name + " --out " + dir +
                            (name == "alloc-bench" ? " --trials 300" : "") + " > " + dir + ".log 2>&1";
    fs::create_directories(dir);
    const int arc = std::system(cmd.c_str());
    std::ifstream logf(dir + ".log");
    r << "### " << name << (arc == 0 ? "" : " (FAILED)") << "\n\n```\n" << logf.rdbuf() << "```\n\n";
  }
}

}  // namespace

int CmdDemo(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--out", "--seconds"});
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "info"));
  auto log = runtime::MakeLogger("demo");
  const std::string out = a.Get("--out", "results/demo");
  const double seconds = a.GetDouble("--seconds", 10.0);
  fs::create_directories(out);
  const auto dds = DdsFromArgs(a);
  const std::string bringup = SourceDir() + "/bringup/demo.yaml";
  log->info(
      "demo: the runtime exchange ({}), the flight and ground missions and the failsafe in the SIL twin, the "
      "air/ground energy comparison and the design analyses; report in {}/report.md",
      bringup, out);
  const RuntimeExchange ex = ObserveRuntimeExchange(dds, bringup, out, seconds);
  WriteExchangeMetrics(out, ex);
  const std::string plot = "/usr/bin/python3 " + SourceDir() + "/tools/analysis/plot_demo.py " + out;
  const bool plotted = std::system(plot.c_str()) == 0;
  std::ofstream r(out + "/report.md");
  WriteExchangeSection(r, ex, bringup, dds.domain_id, plotted);
  // The paper's flight experiments and the mocap-loss failsafe, each a scenario run of the flight
  // stack (bringup/sil_flight.yaml: five processes) driven through the supervisor.
  double circle_energy = NAN;
  const bool flight_ok = WriteFlightSection(r, dds, out, 1, &circle_energy);
  log->info("flight scenarios: {}", flight_ok ? "all passed" : "FAILED (see the report)");
  // The ground experiments and the air/ground energy comparison (bringup/sim_ground_container.yaml).
  const bool ground_ok = WriteGroundSection(r, dds, out, 1, circle_energy);
  log->info("ground scenarios: {}", ground_ok ? "all passed" : "FAILED (see the report)");
  const bool aerial_ok = WriteAerialSection(r, dds, out, 1);
  log->info("aerial manipulation: {}", aerial_ok ? "all passed" : "FAILED (see the report)");
  const bool campaigns_ok = WriteCampaignSection(r, dds, out);
  log->info("seed campaigns: {}", campaigns_ok ? "all seeds passed" : "FAILED (see the report)");
  WriteAnalysesSection(r, out);
  log->info("wrote {}/report.md: pose {:.1f} Hz, echo {:.1f} Hz, hop median {:.0f} us p99 {:.0f} us", out, ex.pose_hz,
            ex.echo_hz, ex.latency_us.Quantile(0.5), ex.latency_us.Quantile(0.99));
  const bool ok =
      ex.launch_rc == 0 && ex.n_echo > 0 && ex.delivered > 0.9 && flight_ok && ground_ok && aerial_ok && campaigns_ok;
  if (!ok)
    log->error(
        "demo failed: launcher exit {}, {} echoes for {} poses, flight scenarios passed: {}, ground scenarios passed: "
        "{}, aerial manipulation passed: {}, campaigns passed: {}",
        ex.launch_rc, ex.n_echo, ex.n_pose, flight_ok, ground_ok, aerial_ok, campaigns_ok);
  return ok ? 0 : 1;
}

}  // namespace delta::tools
