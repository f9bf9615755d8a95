// delta bench replay FILE.mcap: the memory and the time `delta replay` takes to get a recording
// ready (every message checked, indexed by time), from the mapped file, against the baseline of
// the same run: the whole file read in first, each message copied (ReadMcap; replay did that
// until it mapped the file, and kept every message decoded besides). Memory is the anonymous
// resident set (RssAnon) the prepared replay holds; the mapped file's pages are the kernel's page
// cache, dropped under pressure, and not counted.
#include "bench_replay.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "delta/runtime/error.hpp"
#include "mcap_error.hpp"
#include "mcap_replay.hpp"
#include "usage.hpp"

namespace delta::tools {

namespace {

double RssAnonMb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("RssAnon:", 0) == 0) return std::stod(line.substr(8)) / 1024.0;  // kB
  }
  throw std::runtime_error("bench replay: no RssAnon in /proc/self/status");
}

struct Setup {
  double anon_mb, seconds;
  size_t messages;
};

// Prepares a replay with `make` and measures what it holds while it is alive (`make` may keep
// more alive through its captures: the baseline's contents).
template <class Make>
Setup Measure(const Make& make) {
  const double before = RssAnonMb();
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<recording::McapReplay> replay = make();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {RssAnonMb() - before, seconds, replay->message_count()};
}

}  // namespace

int BenchReplay(const Args& a) {
  if (a.positional().size() != 2) throw runtime::ConfigError(Usage("bench"));
  const std::string path = a.positional()[1];
  const recording::ReplayOptions options{.include_commands = true};
  try {
    // The mapped way first: the baseline's freed heap could otherwise be reused by it unseen.
    const Setup mapped = Measure([&] { return std::make_unique<recording::McapReplay>(path, options); });
    std::unique_ptr<recording::McapContents> contents;  // the baseline's, held until it is measured
    const Setup in_memory = Measure([&] {
      contents = std::make_unique<recording::McapContents>(recording::ReadMcap(path));
      return std::make_unique<recording::McapReplay>(*contents, options);
    });
    std::printf("recording: %s, %zu message(s)\n", path.c_str(), mapped.messages);
    std::printf("replay_setup_anon_mb_mapped=%.1f\n", mapped.anon_mb);
    std::printf("replay_setup_anon_mb_read_in=%.1f  (baseline, same run)\n", in_memory.anon_mb);
    std::printf("replay_setup_anon_ratio=%.3f\n", mapped.anon_mb / std::max(in_memory.anon_mb, 1e-3));
    std::printf("replay_setup_s_mapped=%.3f\n", mapped.seconds);
    std::printf("replay_setup_s_read_in=%.3f  (baseline, same run)\n", in_memory.seconds);
    std::printf("replay_setup_time_ratio=%.3f\n", mapped.seconds / std::max(in_memory.seconds, 1e-9));
  } catch (const recording::McapError& e) {
    throw runtime::ConfigError(e.what());
  }
  return 0;
}

}  // namespace delta::tools
