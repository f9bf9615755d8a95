#include "delta/runtime/thread_policy.hpp"

#include <cstring>

#include <pthread.h>
#include <sched.h>

#include "delta/runtime/error.hpp"

namespace delta::runtime {

static_assert(CPU_SETSIZE > kMaxCpuIndex);

void ApplyThreadPolicy(const ThreadPolicy& p, const std::string& who) {
  if (!p.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::string list;
    for (int c : p.cpus) {
      if (c < 0 || c > kMaxCpuIndex)
        throw ConfigError(who + ": cpu " + std::to_string(c) + " is out of range 0.." + std::to_string(kMaxCpuIndex));
      CPU_SET(c, &set);
      if (!list.empty()) list += ',';
      list += std::to_string(c);
    }
    if (const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set); e != 0) {
      throw ConfigError(who + ": cannot run on cpus [" + list + "]: " + std::strerror(e) +
                        " (is every listed CPU online?)");
    }
  }
  if (p.rt_priority) {
    const int prio = *p.rt_priority;
    if (prio < kMinRtPriority || prio > kMaxRtPriority) {
      throw ConfigError(who + ": rt_priority " + std::to_string(prio) + " is outside " +
                        std::to_string(kMinRtPriority) + ".." + std::to_string(kMaxRtPriority));
    }
    sched_param sp{};
    sp.sched_priority = prio;
    if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); e != 0) {
      throw ConfigError(who + ": cannot set SCHED_FIFO priority " + std::to_string(prio) + ": " + std::strerror(e) +
                        " (needs root, CAP_SYS_NICE or an rtprio limit in /etc/security/limits.conf)");
    }
  }
}

}  // namespace delta::runtime
