// delta topic list | echo TOPIC | hz TOPIC
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include <signal.h>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"
#include "delta/runtime/logging.hpp"
#include "delta/runtime/stats.hpp"
#include "delta/runtime/topic.hpp"
#include "message_printer.hpp"
#include "topic_types.hpp"
#include "type_dispatch.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

using Clock = std::chrono::steady_clock;

// Request/latched topics keep their reliability in tools so
// that they match (a best-effort reader would also match, but would miss latched history).
msg::QosClass ToolReaderClass(msg::QosClass c) { return c == msg::QosClass::kCommand ? msg::QosClass::kStream : c; }

bool Interrupted() { return runtime::StopSignalPending(); }

int List(const Args& a) {
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  std::map<std::string, std::pair<std::string, int>> topics;
  for (const auto& e :
       DiscoverPublications(p, std::chrono::milliseconds(static_cast<int>(a.GetDouble("--wait", 1.0) * 1000)))) {
    if (e.topic.rfind("DCPS", 0) == 0) continue;
    auto& t = topics[e.topic];
    t.first = e.type;
    ++t.second;
  }
  for (const auto& [name, t] : topics)
    std::printf("%s  [%s]  %d publisher(s)\n", name.c_str(), t.first.c_str(), t.second);
  if (topics.empty()) std::printf("(no publications on domain %d)\n", p.config().domain_id);
  return 0;
}

int Echo(const Args& a, const std::string& topic) {
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  msg::QosClass qos;
  const std::string type = TypeOf(p, topic, &qos);
  const long count = static_cast<long>(a.GetDouble("--count", 0));
  const double timeout = a.GetDouble("--timeout", 0);
  int rc = 0;
  if (!WithType(type, [&]<class T>() {
        runtime::Reader<T> r(p, topic, ToolReaderClass(qos));
        std::vector<runtime::Received<T>> buf;
        long printed = 0;
        const auto t0 = Clock::now();
        while (!Interrupted() && (count == 0 || printed < count)) {
          if (timeout > 0 && std::chrono::duration<double>(Clock::now() - t0).count() > timeout) {
            std::fprintf(stderr, "delta topic echo: no%s sample on '%s' within %.1f s\n", printed ? " further" : "",
                         topic.c_str(), timeout);
            rc = printed ? 0 : 1;
            break;
          }
          buf.clear();
          const size_t n = r.Take(buf, 64);
          for (size_t i = 0; i < n && (count == 0 || printed < count); ++i, ++printed) {
            std::printf("%s---\n", ToYaml(buf[i].value).c_str());
          }
          std::fflush(stdout);
          if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
      })) {
    throw runtime::ConfigError("topic '" + topic + "' has type '" + type + "', which is not a DELTA message type");
  }
  return rc;
}

int Hz(const Args& a, const std::string& topic) {
  runtime::Participant p(DdsFromArgs(a), {"delta-cli", ""});
  msg::QosClass qos;
  const std::string type = TypeOf(p, topic, &qos);
  const double window = a.GetDouble("--window", 1.0);
  const long reports = static_cast<long>(a.GetDouble("--count", 0));
  WithType(type, [&]<class T>() {
    runtime::Reader<T> r(p, topic, ToolReaderClass(qos));
    std::vector<runtime::Received<T>> buf;
    runtime::SampleWindow gaps(100000);
    std::optional<Clock::time_point> last;
    auto window_start = Clock::now();
    long done = 0, n_window = 0;
    bool waiting_said = false;
    while (!Interrupted() && (reports == 0 || done < reports)) {
      buf.clear();
      const size_t n = r.Take(buf, 256);
      const auto now = Clock::now();
      if (!last && n > 0) window_start = now;
      for (size_t i = 0; i < n; ++i) {
        if (last) gaps.Add(std::chrono::duration<double>(now - *last).count());
        last = now;
        ++n_window;
      }
      if (!last) {
        // Windows start at the first sample: before it, discovery (up to ~1 s with several
        // processes) would show as a silent window.
        if (std::chrono::duration<double>(now - window_start).count() >= window && !waiting_said) {
          std::printf("waiting for the first message on '%s'...\n", topic.c_str());
          std::fflush(stdout);
          waiting_said = true;
        }
        if (n == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      if (std::chrono::duration<double>(now - window_start).count() >= window) {
        const double secs = std::chrono::duration<double>(now - window_start).count();
        if (n_window > 1) {
          const double med = gaps.Quantile(0.5);
          std::printf(
              "average rate: %.2f Hz  median period: %.3f ms  jitter p99-p1: %.3f ms  max gap: %.3f ms  (%ld msgs in "
              "%.2f s)\n",
              static_cast<double>(gaps.total()) / secs, med * 1e3, (gaps.Quantile(0.99) - gaps.Quantile(0.01)) * 1e3,
              gaps.max() * 1e3, n_window, secs);
        } else {
          std::printf("no new messages on '%s' in %.2f s\n", topic.c_str(), secs);
        }
        std::fflush(stdout);
        gaps = runtime::SampleWindow(100000);
        n_window = 0;
        window_start = now;
        ++done;
      }
      // Arrival times are taken on wake-up: a short sleep keeps CPU low and adds < 0.2 ms.
      if (n == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  return 0;
}

}  // namespace

int CmdTopic(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--count", "--timeout", "--window", "--wait"});
  Args a(argc, argv, 2, flags, {});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  const auto& pos = a.positional();
  if (pos.empty()) throw runtime::ConfigError(Usage("topic"));
  if (pos[0] == "list") return List(a);
  if (pos.size() < 2) throw runtime::ConfigError("delta topic " + pos[0] + ": missing TOPIC");
  if (pos[0] == "echo") return Echo(a, pos[1]);
  if (pos[0] == "hz") return Hz(a, pos[1]);
  throw runtime::ConfigError("unknown topic verb '" + pos[0] + "' (list, echo, hz)");
}

}  // namespace delta::tools
