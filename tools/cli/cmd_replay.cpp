// delta replay FILE.mcap [--rate R] [--topic T]... [--include-commands] [--delay S]
// Republishes a recording, into the partition "replay" unless --partition says otherwise (a
// replay must not drive a live robot by default), never commands unless --include-commands.
#include <cstdio>
#include <memory>

#include "cli_args.hpp"
#include "commands.hpp"
#include "delta/runtime/error.hpp"
#include "delta/runtime/host.hpp"
#include "delta/runtime/logging.hpp"
#include "mcap_error.hpp"
#include "mcap_replay.hpp"
#include "usage.hpp"

namespace delta::tools {

int CmdReplay(int argc, char** argv) {
  auto flags = kDdsFlags;
  flags.insert(flags.end(), {"--rate", "--topic", "--delay"});
  Args a(argc, argv, 2, flags, {"--include-commands"});
  runtime::ConfigureLogging(a.Get("--log-level", "warn"));
  if (a.positional().size() != 1) throw runtime::ConfigError(Usage("replay"));
  const std::string path = a.positional()[0];
  recording::ReplayOptions o;
  o.rate = a.GetDouble("--rate", 1.0);
  o.include_commands = a.Has("--include-commands");
  o.topics = a.All("--topic");
  o.start_delay_s = a.GetDouble("--delay", 1.0);
  // Every message is checked before the first is published; the file is mapped, not read in.
  std::unique_ptr<recording::McapReplay> replay;
  try {
    replay = std::make_unique<recording::McapReplay>(path, o);
  } catch (const recording::McapError& e) {
    throw runtime::ConfigError(std::string(e.what()) + "; nothing was published");
  }
  if (!replay->complete()) std::fprintf(stderr, "delta replay: %s: %s\n", path.c_str(), replay->truncation().c_str());
  auto dds = DdsFromArgs(a);
  if (!a.Has("--partition")) dds.partition = dds.partition.empty() ? "replay" : dds.partition + "-replay";
  runtime::Participant p(dds, {"delta-replay", ""});
  std::string skipped;
  for (const auto& t : replay->skipped_commands()) skipped += (skipped.empty() ? "" : ", ") + t.name;
  if (!skipped.empty())
    std::fprintf(stderr, "delta replay: leaving out the command topics (--include-commands replays them): %s\n",
                 skipped.c_str());
  std::fprintf(stderr, "delta replay: %zu message(s) on %zu topic(s) into domain %d partition '%s' at %.2gx\n",
               replay->message_count(), replay->published().size(), dds.domain_id, dds.partition.c_str(), o.rate);
  const size_t n = replay->Run(p, [] { return runtime::StopSignalPending(); });
  std::fprintf(stderr, "delta replay: published %zu message(s)\n", n);
  return 0;
}

}  // namespace delta::tools
