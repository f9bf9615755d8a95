#include "scenario/demo_recording.hpp"

#include <filesystem>

#include "mcap_error.hpp"
#include "mcap_reader.hpp"

namespace delta::tools::report {

void RecordingLine(std::ostream& r, const Metrics& m, const std::string& dir) {
  const std::string path = m.Text("recording");
  if (path.empty()) return;
  const std::string name = std::filesystem::path(path).filename().string();
  r << "Recording: [" << dir << "/" << name << "](" << dir << "/" << name << ")";
  try {
    size_t messages = 0;
    const recording::McapFile file(path);
    const auto c = recording::ScanMcap(file, [&](const recording::McapMessageView&) { ++messages; });
    r << " — " << messages << " messages on " << c.channels.size() << " topics in " << c.chunks << " chunks, "
      << (c.complete ? "complete" : "TRUNCATED: " + c.truncation)
      << " (MCAP, cdr + omgidl: opens in Foxglove; `./delta record --info` summarises it, `./delta replay` "
         "republishes it into the partition `replay`).\n\n";
  } catch (const recording::McapError& e) {
    r << " — **unreadable: " << e.what() << "**\n\n";
  }
}

}  // namespace delta::tools::report
