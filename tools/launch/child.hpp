#pragma once
// One supervised child process of the launcher: spawned with its stdout/stderr on a pipe whose
// lines are echoed with a "[name] " prefix by a reader thread.
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/types.h>

namespace delta::tools {

// fork + exec of `argv` (PATH lookup) with `env` entries added, the signal mask cleared (our
// processes block SIGINT/SIGTERM for sigwait) and stdout/stderr on `out_fd` (-1: inherited).
// The caller's stdout is flushed first so that the child cannot print it again.
pid_t SpawnProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env, int out_fd);

class Child {
 public:
  Child(const std::string& name, const std::vector<std::string>& argv, const std::vector<std::string>& env);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  void Signal(int sig) const;
  // Non-blocking; the exit code (or 128 + signal) once the child has exited.
  std::optional<int> Poll();

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::thread reader_;
  std::optional<int> status_;
};

}  // namespace delta::tools
