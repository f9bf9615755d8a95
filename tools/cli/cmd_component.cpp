// delta component list
#include <chrono>
#include <cstdio>
#include <thread>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/liveness_monitor.hpp"
#include "delta/runtime/logging.hpp"
#include "usage.hpp"

namespace delta::tools {

int CmdComponent(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.push_back("--wait");
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  if (a.positional().empty() || a.positional()[0] != "list") throw runtime::ConfigError(Usage("component"));
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  runtime::LivenessMonitor m(p);
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(a.GetDouble("--wait", 1.0) * 1000));
  while (std::chrono::steady_clock::now() < until) {
    m.Poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  m.Poll();
  std::printf("%-24s %-22s %-16s %-20s %7s %-10s %10s %7s  %s\n", "NAME", "TYPE", "PROCESS", "HOST", "PID", "STATE",
              "TICKS", "ERRORS", "MESSAGE");
  for (const auto& [name, v] : m.components()) {
    const auto& s = v.last;
    std::printf("%-24s %-22s %-16s %-20s %7d %-10s %10llu %7llu  %s\n", name.c_str(), s.type, s.process, s.host, s.pid,
                v.alive ? std::string(msg::EnumName(s.state)).substr(5).c_str() : "DEAD",
                static_cast<unsigned long long>(s.tick_count), static_cast<unsigned long long>(s.error_count),
                s.message);
  }
  if (m.components().empty()) std::printf("(no components on domain %d)\n", p.config().domain_id);
  return 0;
}

}  // namespace delta::tools
