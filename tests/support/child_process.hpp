#pragma once
// A child process for multi-process tests: spawned with fork/exec, output to a log file,
// killed (SIGTERM or SIGKILL) and reaped on destruction.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace delta::testing {

class ChildProcess {
 public:
  ChildProcess(std::vector<std::string> argv, std::string log_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void Signal(int sig);
  // Exit status (WEXITSTATUS, or 128+signal) once exited within the timeout.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  std::string Log() const;

 private:
  pid_t pid_ = -1;
  std::string log_path_;
  std::optional<int> status_;
};

}  // namespace delta::testing
