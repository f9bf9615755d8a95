#pragma once
// Real-time scheduling of an executor thread: SCHED_FIFO priority and CPU affinity, as a robot's
// onboard PC needs them for the control chain (bringup keys `rt_priority`, `cpus`). Applied by
// the thread itself before its first activation; a policy the system refuses (no CAP_SYS_NICE or
// rtprio limit, an offline CPU) is an error that stops the host, never silently a normal thread.
#include <optional>
#include <string>
#include <vector>

namespace delta::runtime {

struct ThreadPolicy {
  std::optional<int> rt_priority;  // SCHED_FIFO 1..99; none = the default time-sharing policy
  std::vector<int> cpus;           // allowed CPUs; empty = all

  bool empty() const { return !rt_priority && cpus.empty(); }
};

inline constexpr int kMinRtPriority = 1, kMaxRtPriority = 99;
inline constexpr int kMaxCpuIndex = 1023;  // glibc cpu_set_t holds CPUs 0..1023

// Applies `p` to the calling thread; throws ConfigError naming `who`, the request and the reason.
void ApplyThreadPolicy(const ThreadPolicy& p, const std::string& who);

}  // namespace delta::runtime
