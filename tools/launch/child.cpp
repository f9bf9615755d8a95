#include "child.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace delta::tools {

namespace {
std::mutex g_print_mu;  // whole lines from different children never interleave
}

pid_t SpawnProcess(const std::vector<std::string>& argv, const std::vector<std::string>& env, int out_fd) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid > 0) return pid;
  if (out_fd >= 0) {
    dup2(out_fd, 1);
    dup2(out_fd, 2);
  }
  // Nothing else of the parent's: Cyclone's sockets are not close-on-exec, and a child holding
  // copies keeps the parent's ports bound (and its participant index taken) after it died.
  close_range(3, ~0U, 0);
  setpgid(0, 0);  // own process group: a terminal's Ctrl-C reaches only the parent
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  for (const auto& e : env) putenv(strdup(e.c_str()));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(strdup(a.c_str()));
  args.push_back(nullptr);
  execvp(args[0], args.data());
  std::fprintf(stderr, "cannot execute '%s': %s\n", args[0], std::strerror(errno));
  _exit(127);
}

Child::Child(const std::string& name, const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);
  pid_ = SpawnProcess(argv, env, fds[1]);
  close(fds[1]);
  out_fd_ = fds[0];
  reader_ = std::thread([fd = out_fd_, prefix = "[" + name + "] "] {
    std::string line;
    char buf[4096];
    for (;;) {
      ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) break;
      for (ssize_t i = 0; i < n; ++i) {
        line.push_back(buf[i]);
        if (buf[i] == '\n') {
          std::lock_guard l(g_print_mu);
          std::fputs((prefix + line).c_str(), stdout);
          std::fflush(stdout);
          line.clear();
        }
      }
    }
    if (!line.empty()) {
      std::lock_guard l(g_print_mu);
      std::fputs((prefix + line + "\n").c_str(), stdout);
      std::fflush(stdout);
    }
  });
}

Child::~Child() {
  if (!status_) {
    Signal(SIGKILL);
    int st = 0;
    waitpid(pid_, &st, 0);
  }
  if (reader_.joinable()) reader_.join();
  if (out_fd_ >= 0) close(out_fd_);
}

void Child::Signal(int sig) const {
  if (pid_ > 0 && !status_) kill(pid_, sig);
}

std::optional<int> Child::Poll() {
  if (status_) return status_;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) {
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  }
  return status_;
}

}  // namespace delta::tools
