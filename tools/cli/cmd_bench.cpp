// delta bench dds: one-way latency of a typed writer->reader hop through the runtime's executors
// across two processes, against ddsperf ping/pong with the same Cyclone configuration, in the
// same run. One-way = round trip / 2 for both (ddsperf's own convention).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_fuzz.hpp"
#include "bench_replay.hpp"
#include "child.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/logging.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

namespace fs = std::filesystem;

struct Proc {
  pid_t pid = -1;
};

Proc Spawn(const std::vector<std::string>& argv, const std::string& out, const std::vector<std::string>& env) {
  const int fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + out);
  Proc p{SpawnProcess(argv, env, fd)};
  close(fd);
  return p;
}

void Stop(Proc& p) {
  if (p.pid <= 0) return;
  kill(p.pid, SIGTERM);
  int st;
  for (int i = 0; i < 300; ++i) {
    if (waitpid(p.pid, &st, WNOHANG) == p.pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(p.pid, SIGKILL);
  waitpid(p.pid, &st, 0);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Latency {
  double median_us = 0, p99_us = 0;
  size_t samples = 0;
};

Latency RuntimeHop(const std::string& bin, int domain, long samples, const std::string& tmp) {
  const std::string rtt_file = tmp + "/rtt.txt";
  fs::remove(rtt_file);
  const std::string d = std::to_string(domain);
  Proc pong = Spawn({bin + "/delta_host", "--component", "bench_pong:pong", "--domain", d, "--log-level", "warn"},
                    tmp + "/pong.log", {});
  Proc ping = Spawn({bin + "/delta_host", "--component", "bench_ping:ping", "--domain", d, "--log-level", "warn", "-p",
                     "ping.samples:=" + std::to_string(samples), "-p", "ping.output_file:=" + rtt_file},
                    tmp + "/ping.log", {});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(rtt_file) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Stop(ping);
  Stop(pong);
  std::ifstream f(rtt_file);
  if (!f) throw std::runtime_error("runtime ping/pong produced no result (see " + tmp + "/ping.log)");
  std::vector<double> one_way;
  for (double ns; f >> ns;) one_way.push_back(ns * 1e-3 / 2.0);
  // The first round trips include discovery and page faults; ddsperf also drops its first window.
  const size_t skip = std::min<size_t>(one_way.size() / 10, 1000);
  one_way.erase(one_way.begin(), one_way.begin() + static_cast<long>(skip));
  return {Quantile(one_way, 0.5), Quantile(one_way, 0.99), one_way.size()};
}

Latency Ddsperf(int domain, const std::string& mode, double seconds, const std::string& xml_file,
                const std::string& tmp) {
  const std::vector<std::string> env = {"CYCLONEDDS_URI=file://" + xml_file};
  const std::string d = std::to_string(domain);
  const std::string dur = std::to_string(static_cast<int>(seconds) + 2);
  Proc pong = Spawn({"ddsperf", "-D", dur, "-i", d, "pong", mode}, tmp + "/ddsperf_pong.log", env);
  Proc ping = Spawn({"ddsperf", "-D", std::to_string(static_cast<int>(seconds)), "-i", d, "ping", mode},
                    tmp + "/ddsperf_ping.log", env);
  int st;
  waitpid(ping.pid, &st, 0);
  Stop(pong);
  std::ifstream f(tmp + "/ddsperf_ping.log");
  const std::regex line(R"(size \d+ mean [0-9.]+us min [0-9.]+us 50% ([0-9.]+)us 90% [0-9.]+us 99% ([0-9.]+)us)");
  std::vector<double> med, p99;
  for (std::string l; std::getline(f, l);) {
    std::smatch m;
    if (std::regex_search(l, m, line)) {
      med.push_back(std::stod(m[1]));
      p99.push_back(std::stod(m[2]));
    }
  }
  if (med.size() > 1) {  // first window includes start-up
    med.erase(med.begin());
    p99.erase(p99.begin());
  }
  if (med.empty()) throw std::runtime_error("ddsperf printed no latency lines (see " + tmp + "/ddsperf_ping.log)");
  return {Quantile(med, 0.5), Quantile(p99, 0.5), med.size()};
}

}  // namespace

int CmdBench(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--samples", "--seconds", "--runs", "--seed", "--corpus", "--out"});
  Args a(argc, argv, 2, flags, {"--fast"});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  if (!a.positional().empty() && a.positional()[0] == "fuzz") return BenchFuzz(a);
  if (!a.positional().empty() && a.positional()[0] == "replay") return BenchReplay(a);
  if (a.positional().empty() || a.positional()[0] != "dds") throw runtime::ConfigError(Usage("bench"));
  const auto dds = DdsFromArgs(a);
  const long samples = static_cast<long>(a.GetDouble("--samples", 20000));
  const double seconds = a.GetDouble("--seconds", 8);
  const std::string tmp = (fs::temp_directory_path() / ("delta_bench_" + std::to_string(getpid()))).string();
  fs::create_directories(tmp);
  const std::string xml = tmp + "/cyclonedds.xml";
  std::ofstream(xml) << dds.xml;
  std::printf("config: %s, domain %d, %ld round trips (runtime), %.0f s (ddsperf)\n", dds.source.c_str(), dds.domain_id,
              samples, seconds);
  const Latency rt = RuntimeHop(BinDir(), dds.domain_id, samples, tmp);
  std::printf("runtime executors (waitset, 2 processes): one-way median %.1f us  p99 %.1f us  (%zu samples)\n",
              rt.median_us, rt.p99_us, rt.samples);
  const Latency ws = Ddsperf(dds.domain_id, "waitset", seconds, xml, tmp);
  std::printf("ddsperf ping/pong waitset:                one-way median %.1f us  p99 %.1f us  (%zu windows)\n",
              ws.median_us, ws.p99_us, ws.samples);
  const Latency ls = Ddsperf(dds.domain_id, "listener", seconds, xml, tmp);
  std::printf("ddsperf ping/pong listener (default):     one-way median %.1f us  p99 %.1f us  (%zu windows)\n",
              ls.median_us, ls.p99_us, ls.samples);
  std::printf("dds_hop_ratio_vs_listener=%.3f\n", rt.median_us / ls.median_us);
  std::printf("dds_hop_p99_ratio_vs_waitset=%.3f\n", rt.p99_us / ws.p99_us);
  // Baseline: ddsperf in waitset mode, the same wake-up mechanism as the executors.
  std::printf("dds_hop_ratio=%.3f\n", rt.median_us / ws.median_us);
  fs::remove_all(tmp);
  return 0;
}

}  // namespace delta::tools
