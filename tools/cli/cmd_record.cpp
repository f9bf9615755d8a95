// delta record [TOPIC... | --all] -o FILE.mcap [--duration S] | delta record --info FILE.mcap
// A generic recorder: the CDR each topic carries, unchanged, into MCAP (encoding cdr, the IDL as
// the omgidl schema), chunked and indexed, so that Foxglove and other MCAP readers open it. A
// chunk goes to disk every second: a killed recorder loses at most the last second.
#include <chrono>
#include <cstdio>
#include <thread>

#include "cli_args.hpp"
#include "commands.hpp"
#include "dds_recorder.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"
#include "delta/runtime/logging.hpp"
#include "mcap_error.hpp"
#include "mcap_summary.hpp"
#include "topic_types.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

using Clock = std::chrono::steady_clock;

uint64_t WallNs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

std::vector<recording::TopicSpec> Selection(runtime::Participant& p, const Args& a) {
  if (a.Has("--all")) {
    if (!a.positional().empty()) throw runtime::ConfigError("give topics or --all, not both");
    return recording::RegisteredTopics();
  }
  if (a.positional().empty())
    throw runtime::ConfigError("no topic to record (give topics or --all)\n" + Usage("record"));
  std::vector<recording::TopicSpec> out;
  for (const auto& name : a.positional()) {
    msg::QosClass qos;
    const std::string type = TypeOf(p, name, &qos);
    out.push_back({name, type, qos});
  }
  return out;
}

int Record(const Args& a) {
  const std::string path = a.Get("--output");
  if (path.empty()) throw runtime::ConfigError("no output file (-o|--output FILE.mcap)\n" + Usage("record"));
  const double duration = a.GetDouble("--duration", 0.0);
  if (duration < 0) throw runtime::ConfigError("--duration " + a.Get("--duration") + " is negative");
  runtime::Participant p(DdsFromArgs(a), {"delta-record", ""});
  const auto topics = Selection(p, a);
  recording::McapWriter writer(path);
  recording::DdsRecorder recorder(p, topics, writer);
  std::fprintf(stderr, "delta record: %zu topic(s) on domain %d into %s%s\n", topics.size(), p.config().domain_id,
               path.c_str(), duration > 0 ? "" : " (Ctrl-C stops)");
  const auto t0 = Clock::now();
  auto last_flush = t0;
  while (!runtime::StopSignalPending()) {
    const auto now = Clock::now();
    if (duration > 0 && now - t0 >= std::chrono::duration<double>(duration)) break;
    if (recorder.Poll(WallNs()) == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (now - last_flush >= std::chrono::seconds(1)) {
      writer.FlushChunk();
      last_flush = now;
    }
  }
  recorder.Poll(WallNs());
  writer.Close();
  std::fprintf(stderr, "delta record: %llu message(s) in %u chunk(s) to %s\n",
               static_cast<unsigned long long>(writer.message_count()), writer.chunk_count(), path.c_str());
  for (const auto& t : recorder.topics()) {
    if (t.count == 0) std::fprintf(stderr, "  (nothing on %s)\n", t.spec.name.c_str());
  }
  return 0;
}

}  // namespace

int CmdRecord(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--output", "--duration", "--info"});
  Args a(argc, argv, 2, flags, {"--all"});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  try {
    if (a.Has("--info")) {
      const std::string path = a.Get("--info");
      std::fputs(recording::DescribeMcap(path).c_str(), stdout);
      return 0;
    }
    return Record(a);
  } catch (const recording::McapError& e) {
    throw runtime::ConfigError(e.what());
  }
}

}  // namespace delta::tools
