#pragma once
// Helpers for tests that run components in separate delta_host processes on the test domain.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "child_process.hpp"
#include "test_domain.hpp"

namespace delta::testing {

inline std::string TempPath(const std::string& name) {
  return "/tmp/delta_test_" + std::to_string(getpid()) + "_" + name;
}

// Spawns `delta_host --component ...` on the test domain and partition.
inline std::unique_ptr<ChildProcess> SpawnHost(const std::vector<std::string>& extra, const std::string& log_name) {
  std::vector<std::string> argv = {BinDir() + "/delta_host",
                                   "--domain",
                                   std::to_string(TestDomainId()),
                                   "--partition",
                                   TestDds().partition,
                                   "--log-level",
                                   "info"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return std::make_unique<ChildProcess>(argv, TempPath(log_name + ".log"));
}

// Runs `delta <args>` on the test domain; returns exit code and output.
inline std::pair<int, std::string> RunCli(const std::vector<std::string>& args,
                                          std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  std::vector<std::string> argv = {BinDir() + "/delta"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--domain", std::to_string(TestDomainId()), "--partition", TestDds().partition});
  static int n = 0;
  ChildProcess p(argv, TempPath("cli" + std::to_string(++n) + ".log"));
  auto rc = p.Wait(timeout);
  return {rc.value_or(-1), p.Log()};
}

inline bool WaitFor(const std::function<bool()>& cond, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return cond();
}

}  // namespace delta::testing
